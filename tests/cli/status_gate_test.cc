// `proofline status --fail-on` and `--junit`, run as a CI job runs them: the exit
// status for every gated state, and the JUnit file read by xmllint against a JUnit
// schema and by python3's XML parser (independent consumers, not a string compare).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"
#include "tests/support/build_paths.h"

namespace proofline::cli_test {
namespace {

class StatusGateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    write_agent(dir_, "doubles.sh", 2.5);
    write_agent(dir_, "flat.sh", 1.2);
    write_claim(dir_, "grows", "doubles.sh");
    write_claim(dir_, "stays", "flat.sh");
    ASSERT_EQ(proofline(dir_, "register grows.json stays.json").status, 0);
    const Outcome run = proofline(dir_, "run --all");
    ASSERT_EQ(run.status, 0) << run.err;
  }
  ScratchDirectory dir_{"cli-gate"};
};

TEST_F(StatusGateTest, WithoutFailOnABrokenClaimStillExitsZero) {
  const Outcome run = proofline(dir_, "status");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("stays: BROKEN"), std::string::npos) << run.out;
}

TEST_F(StatusGateTest, FailOnBrokenExitsOneWhenAClaimIsBroken) {
  const Outcome run = proofline(dir_, "status --fail-on BROKEN");
  EXPECT_EQ(run.status, 1) << run.err;
  EXPECT_NE(run.err.find("1 claim is in a --fail-on state"), std::string::npos) << run.err;
}

TEST_F(StatusGateTest, FailOnStatesNoClaimIsInExitsZero) {
  EXPECT_EQ(proofline(dir_, "status --fail-on CONTESTED,INCOMPLETE,STALE").status, 0);
  EXPECT_EQ(proofline(dir_, "status --json --fail-on CONTESTED").status, 0);
}

TEST_F(StatusGateTest, FailOnIncompleteCatchesAClaimThatWasNeverRun) {
  write_agent(dir_, "later.sh", 3.0);
  write_claim(dir_, "pending", "later.sh");
  ASSERT_EQ(proofline(dir_, "register pending.json").status, 0);
  EXPECT_EQ(proofline(dir_, "status --fail-on INCOMPLETE").status, 1);
  EXPECT_EQ(proofline(dir_, "status --fail-on CONTESTED").status, 0);
}

TEST_F(StatusGateTest, FailOnStaleCatchesAChangedAgent) {
  EXPECT_EQ(proofline(dir_, "status --fail-on STALE").status, 0);
  write_agent(dir_, "doubles.sh", 2.6);  // new bytes, new SHA-256
  const Outcome run = proofline(dir_, "status --fail-on STALE");
  EXPECT_EQ(run.status, 1) << run.out;
  EXPECT_NE(run.out.find("agent binary changed"), std::string::npos) << run.out;
}

TEST_F(StatusGateTest, AnUnknownStateIsBadInputNamingTheWord) {
  const Outcome run = proofline(dir_, "status --fail-on BROKEN,BORKEN");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("'BORKEN'"), std::string::npos) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST_F(StatusGateTest, JunitFileValidatesAgainstTheJunitSchema) {
  if (std::system("command -v xmllint >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "xmllint (Debian libxml2-utils) is not installed";
  }
  ASSERT_EQ(proofline(dir_, "status --fail-on BROKEN --junit report.xml").status, 1);
  const Outcome check =
      shell(dir_, "xmllint --noout --schema '" + proofline::test_paths::source_dir() +
                      "/tests/cli/testdata/junit.xsd' report.xml");
  EXPECT_EQ(check.status, 0) << check.err;
}

TEST_F(StatusGateTest, JunitFileHasOneTestcasePerClaimAndFailsTheBrokenOne) {
  ASSERT_EQ(proofline(dir_, "status --fail-on BROKEN --junit report.xml").status, 1);
  const Outcome parsed = shell(dir_, "python3 '" + proofline::test_paths::source_dir() +
                                         "/tests/cli/testdata/junit_summary.py' report.xml");
  ASSERT_EQ(parsed.status, 0) << parsed.err;
  EXPECT_NE(parsed.out.find("grows PASS time="), std::string::npos) << parsed.out;
  EXPECT_NE(parsed.out.find("stays FAIL BROKEN: stays is BROKEN: 1 of 1 rebuilds give BROKEN"),
            std::string::npos)
      << parsed.out;
  EXPECT_NE(parsed.out.find("declared 2 1 0 counted 2 1 0"), std::string::npos) << parsed.out;
}

TEST_F(StatusGateTest, JunitWithoutFailOnPassesEveryClaimAndExitsZero) {
  ASSERT_EQ(proofline(dir_, "status --junit report.xml").status, 0);
  const Outcome parsed = shell(dir_, "python3 '" + proofline::test_paths::source_dir() +
                                         "/tests/cli/testdata/junit_summary.py' report.xml");
  ASSERT_EQ(parsed.status, 0) << parsed.err;
  EXPECT_NE(parsed.out.find("declared 2 0 0 counted 2 0 0"), std::string::npos) << parsed.out;
}

// As pytest writes JUnit: an agent failure is an <error> counted in errors=, a
// BROKEN verdict a <failure>; cases carry the time their agents ran, the suite the
// claims' hashes and versions and the ledger head; a STALE message quotes the
// staleness. Checked against the schema by xmllint and read by python3.
TEST_F(StatusGateTest, JunitIsWrittenAsPytestWritesItAndTwoConsumersAgree) {
  write_file(dir_.file("crash.sh"), "#!/bin/sh\necho 'agent exploded' >&2\nexit 3\n");
  write_file(dir_.file("slow.sh"),
             "#!/bin/sh\nsleep 0.4\necho '{\"protocol\": 1, \"agent\": {\"name\": \"slow\", "
             "\"version\": \"1\"}, \"metrics\": {\"y\": {\"x_name\": \"alpha\", \"x\": [1, 2], "
             "\"y\": [1.0, 3.0]}}, \"checks\": []}'\n");
  ::chmod(dir_.file("crash.sh").c_str(), 0755);
  ::chmod(dir_.file("slow.sh").c_str(), 0755);
  write_claim(dir_, "fails", "crash.sh");
  write_claim(dir_, "slow", "slow.sh");
  ASSERT_EQ(proofline(dir_, "register fails.json slow.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run").status, 1);
  write_agent(dir_, "doubles.sh", 2.6);  // grows goes stale
  const Outcome gate =
      proofline(dir_, "status --fail-on broken,contested,incomplete,stale --junit report.xml");
  EXPECT_EQ(gate.status, 1) << gate.err;
  if (std::system("command -v xmllint >/dev/null 2>&1") == 0) {
    const Outcome check =
        shell(dir_, "xmllint --noout --schema '" + proofline::test_paths::source_dir() +
                        "/tests/cli/testdata/junit.xsd' report.xml");
    EXPECT_EQ(check.status, 0) << check.err;
  } else {
    ADD_FAILURE() << "xmllint (Debian libxml2-utils) is not installed";
  }
  const Outcome parsed = shell(dir_, "python3 '" + proofline::test_paths::source_dir() +
                                         "/tests/cli/testdata/junit_summary.py' report.xml");
  ASSERT_EQ(parsed.status, 0) << parsed.err;
  const std::string& out = parsed.out;
  EXPECT_NE(out.find("fails ERROR INCOMPLETE: fails is INCOMPLETE: "), std::string::npos) << out;
  EXPECT_NE(out.find("stays FAIL BROKEN: stays is BROKEN: 1 of 1 rebuilds give BROKEN"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("grows FAIL STALE: grows is STALE: rebuilds[0]"), std::string::npos) << out;
  EXPECT_NE(out.find("agent binary changed"), std::string::npos) << out;
  EXPECT_NE(out.find("slow PASS"), std::string::npos) << out;
  EXPECT_NE(out.find("declared 4 2 1 counted 4 2 1"), std::string::npos) << out;
  // The slow agent slept 0.4 s: its case's time is at least that, and under a minute.
  const std::size_t at = out.find("slow PASS time=");
  ASSERT_NE(at, std::string::npos) << out;
  const double seconds = std::stod(out.substr(at + 15));
  EXPECT_GE(seconds, 0.4) << out;
  EXPECT_LT(seconds, 60.0) << out;
  // Properties: each claim's hash as `show --json` gives it, the head as `head` prints it.
  const Outcome show = proofline(dir_, "show slow --json");
  const std::string hash = nlohmann::json::parse(show.out).at("hash").get<std::string>();
  EXPECT_NE(out.find("property claim.slow.sha256 " + hash + "\n"), std::string::npos) << out;
  EXPECT_NE(out.find("property claim.slow.version 1\n"), std::string::npos) << out;
  const Outcome head = proofline(dir_, "head");
  ASSERT_EQ(head.status, 0) << head.err;
  EXPECT_NE(out.find("property ledger.head " + head.out), std::string::npos) << out << head.out;
  EXPECT_NE(out.find("property proofline.version "), std::string::npos) << out;
}

}  // namespace
}  // namespace proofline::cli_test
