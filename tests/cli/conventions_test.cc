// The command-line conventions a user expects, on both programs: --version, global
// options before the subcommand, a typo answered with the nearest command, --json
// where output is read by programs, and generated completion and man pages that
// bash, zsh and groff accept.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"
#include "tests/support/build_paths.h"

namespace proofline::cli_test {
namespace {

class ConventionsTest : public ::testing::Test {
 protected:
  // claims/grows.json with its agent, for `demo --claims claims`.
  void write_demo_claims() {
    ASSERT_EQ(shell(dir_, "mkdir claims").status, 0);
    write_agent(dir_, "claims/doubles.sh", 2.5);
    write_file(dir_.file("claims/grows.json"), read_file(write_claim(dir_, "grows", "doubles.sh")));
  }
  ScratchDirectory dir_{"cli-conventions"};
};

TEST_F(ConventionsTest, VersionNamesVersionCommitAndProtocolOnBothPrograms) {
  const Outcome git =
      shell(dir_, "git -C '" + proofline::test_paths::source_dir() + "' rev-parse HEAD");
  for (const std::string program : {"proofline", "ffsm"}) {
    const Outcome run = shell(dir_, bin(program) + " --version");
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.out.rfind(program + " 0.", 0), 0u) << run.out;
    EXPECT_NE(run.out.find(", protocol 1)"), std::string::npos) << run.out;
    if (git.status == 0) {  // the commit the build was stamped with is the checkout's
      EXPECT_NE(run.out.find("(commit " + git.out.substr(0, 40)), std::string::npos) << run.out;
    }
  }
}

TEST_F(ConventionsTest, LedgerBeforeTheSubcommandIsUsedByIt) {
  write_agent(dir_, "doubles.sh", 2.5);
  write_claim(dir_, "grows", "doubles.sh");
  ASSERT_EQ(proofline(dir_, "--ledger other.db register grows.json").status, 0);
  const Outcome run = proofline(dir_, "--ledger other.db status");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("grows: INCOMPLETE"), std::string::npos) << run.out;
  EXPECT_NE(proofline(dir_, "status").status, 0);  // nothing at the default proofline.db
}

TEST_F(ConventionsTest, AnUnknownCommandIsNamedWithTheNearestOne) {
  const Outcome run = proofline(dir_, "stauts");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("unknown command 'stauts'; did you mean 'status'?"), std::string::npos)
      << run.err;
  const Outcome far = proofline(dir_, "--ledger x.db xyzzyq");
  EXPECT_EQ(far.status, 2);
  EXPECT_NE(far.err.find("unknown command 'xyzzyq'"), std::string::npos) << far.err;
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
  const Outcome nested = proofline(dir_, "diff clam c");
  EXPECT_EQ(nested.status, 2);
  EXPECT_NE(nested.err.find("proofline diff: unknown command 'clam'; did you mean 'claim'?"),
            std::string::npos)
      << nested.err;
  const Outcome ffsm = shell(dir_, bin("ffsm") + " conditionning");
  EXPECT_NE(ffsm.err.find("did you mean 'conditioning'?"), std::string::npos) << ffsm.err;
}

TEST_F(ConventionsTest, DemoJsonIsOneDocumentWithTheRunAndEveryClaim) {
  write_demo_claims();
  const Outcome run = proofline(dir_, "demo --claims claims --dir out --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  EXPECT_EQ(out["run"]["recorded"], 1);
  EXPECT_EQ(out["claims"][0]["id"], "grows");
  EXPECT_EQ(out["claims"][0]["status"], "CONFIRMED");
  EXPECT_TRUE(out["run"]["elapsed_seconds"].is_number());
}

// The significant digits of the duration that ends `line` ("... in 0.0123 s").
std::size_t duration_digits(const std::string& line) {
  const std::string seconds = line.substr(line.rfind(" in ") + 4);
  std::size_t digits = 0;  // significant digits: all digits after leading zeros
  bool leading = true;
  for (char c : seconds.substr(0, seconds.find(' '))) {
    if (c < '0' || c > '9') continue;
    if (leading && c == '0') continue;
    leading = false;
    ++digits;
  }
  return digits;
}

TEST_F(ConventionsTest, DemoTextSaysOneJobAndTimesWithThreeDigits) {
  write_demo_claims();
  const Outcome run = proofline(dir_, "demo --claims claims --dir out");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::size_t at = run.out.find("run: 1 job recorded (0 ERROR), 0 already recorded, in ");
  ASSERT_NE(at, std::string::npos) << run.out;
  const std::string line = run.out.substr(at, run.out.find('\n', at) - at);
  EXPECT_LE(duration_digits(line), 3u) << line;
}

TEST_F(ConventionsTest, RunTextTimesWithThreeDigits) {
  write_agent(dir_, "doubles.sh", 2.5);
  write_claim(dir_, "grows", "doubles.sh");
  ASSERT_EQ(proofline(dir_, "register grows.json").status, 0);
  const Outcome run = proofline(dir_, "run --all");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::size_t at = run.out.find("ran 1 job (0 ERROR), skipped 0, in ");
  ASSERT_NE(at, std::string::npos) << run.out;
  const std::string line = run.out.substr(at, run.out.find('\n', at) - at);
  EXPECT_LE(duration_digits(line), 3u) << line;
  EXPECT_EQ(line.substr(line.size() - 2), " s") << line;
}

TEST_F(ConventionsTest, BashCompletionCompletesCommandsAndTheirOptions) {
  const Outcome script = proofline(dir_, "completion bash");
  ASSERT_EQ(script.status, 0) << script.err;
  write_file(dir_.file("proofline.bash"), script.out);
  auto complete = [&](const std::string& words, int current) {
    return shell(dir_, "bash -c 'source ./proofline.bash; COMP_WORDS=(" + words + "); COMP_CWORD=" +
                           std::to_string(current) + "; _proofline; echo \"${COMPREPLY[*]}\"'")
        .out;
  };
  EXPECT_EQ(complete("proofline sta", 1), "status\n");
  EXPECT_EQ(complete("proofline status --fa", 2), "--fail-on\n");
  EXPECT_EQ(complete("proofline --ledger x.db status --ju", 4), "--junit\n");
  EXPECT_EQ(complete("proofline diff cl", 2), "claim\n");
}

// Values as well as names: --fail-on states (after a comma too), claim ids from the
// ledger the line names, and file paths for files.
TEST_F(ConventionsTest, BashCompletionOffersStatesClaimIdsAndFiles) {
  write_agent(dir_, "doubles.sh", 2.5);
  write_claim(dir_, "grows", "doubles.sh");
  write_claim(dir_, "gone", "doubles.sh");
  ASSERT_EQ(proofline(dir_, "--ledger l.db register grows.json gone.json").status, 0);
  const Outcome script = proofline(dir_, "completion bash");
  ASSERT_EQ(script.status, 0) << script.err;
  write_file(dir_.file("proofline.bash"), script.out);
  auto complete = [&](const std::string& words, int current) {
    return shell(dir_, "PATH='" + test_paths::bin_dir() +
                           "':$PATH bash -c 'source ./proofline.bash; COMP_WORDS=(" + words +
                           "); COMP_CWORD=" + std::to_string(current) +
                           "; _proofline; echo \"${COMPREPLY[*]}\"'")
        .out;
  };
  EXPECT_EQ(complete("proofline status --fail-on BR", 3), "BROKEN\n");
  EXPECT_EQ(complete("proofline status --fail-on BROKEN,CON", 3),
            "BROKEN,CONFIRMED BROKEN,CONTESTED\n");
  EXPECT_EQ(complete("proofline --ledger l.db show gr", 4), "grows\n");
  EXPECT_EQ(complete("proofline --ledger l.db run g", 4), "grows gone\n");
  EXPECT_EQ(complete("proofline --ledger l.db log --claim go", 5), "gone\n");
  EXPECT_EQ(complete("proofline register gro", 2), "grows.json\n");
  EXPECT_EQ(complete("proofline status --junit gon", 3), "gone.json\n");
}

TEST_F(ConventionsTest, ZshCompletionIsAValidCompdefFunction) {
  if (shell(dir_, "command -v zsh").status != 0) GTEST_SKIP() << "zsh is not installed";
  const Outcome script = proofline(dir_, "completion zsh");
  ASSERT_EQ(script.status, 0) << script.err;
  EXPECT_EQ(script.out.rfind("#compdef proofline\n", 0), 0u);
  write_file(dir_.file("_proofline"), script.out);
  const Outcome syntax = shell(dir_, "zsh -n _proofline");
  EXPECT_EQ(syntax.status, 0) << syntax.err;
  // Outcome it with compadd stubbed: the candidates after "proofline status".
  const Outcome candidates =
      shell(dir_,
            "zsh -c 'compadd() { shift; print -l -- \"$@\"; }; words=(proofline status --); "
            "CURRENT=3; source ./_proofline' ");
  EXPECT_NE(candidates.out.find("--fail-on\n"), std::string::npos) << candidates.out;
}

TEST_F(ConventionsTest, ManPagesFormatWithoutWarningsAndListEveryCommand) {
  for (const std::string program : {"proofline", "ffsm"}) {
    const Outcome page = shell(dir_, bin(program) + " man");
    ASSERT_EQ(page.status, 0) << page.err;
    write_file(dir_.file(program + ".1"), page.out);
    const Outcome formatted = shell(dir_, "groff -man -Tutf8 -ww " + program + ".1");
    EXPECT_EQ(formatted.status, 0) << formatted.err;
    EXPECT_EQ(formatted.err, "") << program;
    const Outcome plain = shell(dir_, "groff -man -Tascii -P-c -P-b -P-u " + program + ".1");
    EXPECT_NE(plain.out.find("EXIT STATUS"), std::string::npos) << plain.out;
  }
  const Outcome formatted = shell(dir_, "groff -man -Tascii -P-c -P-b -P-u proofline.1");
  for (const char* command : {"proofline status", "proofline diff claim", "proofline run"}) {
    EXPECT_NE(formatted.out.find(command), std::string::npos) << command;
  }
  EXPECT_NE(formatted.out.find("--fail-on"), std::string::npos);
  for (const char* section : {"CLAIM FILES", "AGENT PROTOCOL", "EXIT STATUS", "FILES"}) {
    EXPECT_NE(formatted.out.find(section), std::string::npos) << section;
  }
  EXPECT_NE(formatted.out.find("--job"), std::string::npos) << "the agent invocation";
  EXPECT_NE(formatted.out.find("\"confirmed\": \"gain >= 2\""), std::string::npos);
}

}  // namespace
}  // namespace proofline::cli_test
