// `proofline diff claim` and `proofline diff ledger`, on a claim registered, run,
// amended and run again by the real programs; text and --json.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"

namespace proofline::cli_test {
namespace {

class DiffTest : public ::testing::Test {
 protected:
  void SetUp() override {
    write_agent(dir_, "flat.sh", 1.2);
    write_agent(dir_, "doubles.sh", 2.5);
    write_claim(dir_, "c", "flat.sh");
    ASSERT_EQ(proofline(dir_, "register c.json").status, 0);  // entry 0
    ASSERT_EQ(proofline(dir_, "run --all").status, 0);        // entry 1: BROKEN
    std::string claim = read_file(write_claim(dir_, "c", "doubles.sh"));
    claim.replace(claim.find("gain >= 2"), 9, "gain >= 2.2");
    write_file(dir_.file("c.json"), claim);
    ASSERT_EQ(proofline(dir_, "amend c.json --reason 'stricter and fixed'").status, 0);  // 2
    ASSERT_EQ(proofline(dir_, "run --all").status, 0);  // entry 3: CONFIRMED
  }
  ScratchDirectory dir_{"cli-diff"};
};

TEST_F(DiffTest, ClaimVersionsShowTheRuleAndAgentChanges) {
  const Outcome run = proofline(dir_, "diff claim c");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("c: version 1 -> 2 (reason: stricter and fixed)"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("rule /rule/confirmed: \"gain >= 2\" -> \"gain >= 2.2\""),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("agents /rebuilds/0/agent: \"./flat.sh\" -> \"./doubles.sh\""),
            std::string::npos)
      << run.out;
}

TEST_F(DiffTest, ClaimVersionsAsJsonArePatchOperations) {
  const Outcome run = proofline(dir_, "diff claim c --from 1 --to 2 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  ASSERT_EQ(out["changes"].size(), 2u) << run.out;
  for (const nlohmann::json& change : out["changes"]) {
    EXPECT_EQ(change["op"], "replace");
    EXPECT_TRUE(change["section"] == "rule" || change["section"] == "agents") << change;
  }
}

TEST_F(DiffTest, APresentationAmendmentIsShownAsAReportChangeAlone) {
  std::string claim = read_file(dir_.file("c.json"));
  claim.insert(claim.rfind('}'),
               R"(, "report": {"plots": [{"metrics": ["y"], "y": {"unit": "m"}}]})");
  write_file(dir_.file("c.json"), claim);
  ASSERT_EQ(proofline(dir_, "amend c.json --reason 'units'").status, 0);
  const Outcome run = proofline(dir_, "diff claim c --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  ASSERT_EQ(out["changes"].size(), 1u) << run.out;
  EXPECT_EQ(out["changes"][0]["section"], "report") << run.out;
  EXPECT_EQ(out["changes"][0]["op"], "add") << run.out;
  const Outcome text = proofline(dir_, "diff claim c");
  EXPECT_NE(text.out.find("  report /report: added "), std::string::npos) << text.out;
}

TEST_F(DiffTest, LedgerSizesShowWhichStatusesAndVerdictsChanged) {
  const Outcome run = proofline(dir_, "diff ledger --from 2 --to 4");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("ledger size 2 -> 4: 1 claim changed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("c: BROKEN (version 1) -> CONFIRMED (version 2)"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("rebuilds[0] ./doubles.sh: no verdict -> CONFIRMED"), std::string::npos)
      << run.out;
  const nlohmann::json out =
      nlohmann::json::parse(proofline(dir_, "diff ledger --from 1 --json").out);
  EXPECT_EQ(out["to"], 4);
  EXPECT_EQ(out["claims"][0]["from"], "INCOMPLETE");
}

TEST_F(DiffTest, BadVersionsAndSizesAreBadInput) {
  Outcome run = proofline(dir_, "diff claim c --from 3");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--from: expected a version from 1 to 2, found 3"), std::string::npos)
      << run.err;
  run = proofline(dir_, "diff ledger --from 9");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("expected a size up to 4"), std::string::npos) << run.err;
  run = proofline(dir_, "diff ledger --from x1");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("expected a ledger size"), std::string::npos) << run.err;
}

TEST(ExtraInputsTest, ChangingADeclaredHelperMakesTheClaimStale) {
  ScratchDirectory dir("cli-inputs");
  write_agent(dir, "doubles.sh", 2.5);
  ASSERT_EQ(shell(dir, "mkdir lib && echo one > helper.py && echo a > lib/a.py").status, 0);
  write_claim(dir, "helped", "doubles.sh", R"(, "inputs": ["helper.py"])");
  std::string claim = read_file(dir.file("helped.json"));
  claim.replace(claim.find("\"agent\": \"./doubles.sh\""), 23,
                "\"agent\": \"./doubles.sh\", \"inputs\": [\"lib/*.py\"]");
  write_file(dir.file("helped.json"), claim);
  ASSERT_EQ(proofline(dir, "register helped.json").status, 0);
  ASSERT_EQ(proofline(dir, "run --all").status, 0);
  EXPECT_EQ(proofline(dir, "status --fail-on STALE").status, 0);

  write_file(dir.file("helper.py"), "two\n");  // the claim's own input
  Outcome run = proofline(dir, "status --fail-on STALE");
  EXPECT_EQ(run.status, 1) << run.out;
  EXPECT_NE(run.out.find("declared inputs helper.py, lib/*.py"), std::string::npos) << run.out;
  ASSERT_EQ(proofline(dir, "run --all").status, 0);  // not skipped: its inputs key changed
  EXPECT_EQ(proofline(dir, "status --fail-on STALE").status, 0);

  write_file(dir.file("lib/b.py"), "new module\n");  // a new file under the agent's glob
  EXPECT_EQ(proofline(dir, "status --fail-on STALE").status, 1);
}

TEST(ExtraInputsTest, InputsThatAreNotAnArrayOfStringsAreBadInput) {
  ScratchDirectory dir("cli-inputs");
  write_agent(dir, "doubles.sh", 2.5);
  write_claim(dir, "bad", "doubles.sh", R"(, "inputs": ["ok.py", 3])");
  const Outcome run = proofline(dir, "register bad.json");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("$.inputs[1]"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace proofline::cli_test
