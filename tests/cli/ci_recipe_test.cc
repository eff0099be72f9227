// The README's CI recipe, run as written: the `- run:` lines of its workflow block
// are read from README.md and run in a scratch repository holding the toy claim and
// a stray JSON file, with build/bin/ standing for this build's programs (the
// bootstrap-and-build line is what produced them). The job must pass, write a JUnit
// file that validates against the JUnit schema, and fail once the ledger is edited.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/cli_run.h"
#include "tests/support/build_paths.h"

namespace proofline::cli_test {
namespace {

namespace fs = std::filesystem;

// The shell lines of the README's CI workflow block, in order.
std::vector<std::string> ci_recipe_lines() {
  const std::string readme = read_file(test_paths::source_dir() + "/README.md");
  const std::size_t start = readme.find("# .github/workflows/claims.yml");
  const std::size_t end = readme.find("```", start);
  std::vector<std::string> lines;
  if (start == std::string::npos || end == std::string::npos) return lines;
  std::istringstream block(readme.substr(start, end - start));
  std::string line;
  while (std::getline(block, line)) {
    if (line.rfind("- run: ", 0) == 0) lines.push_back(line.substr(7));
  }
  return lines;
}

class CiRecipeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_.file(".git"));
    fs::create_directories(dir_.file("claims"));
    fs::create_directories(dir_.file("build"));
    fs::copy_file(test_paths::source_dir() + "/claims/toy-growth.json",
                  dir_.file("claims/toy-growth.json"));
    fs::copy_file(test_paths::source_dir() + "/claims/toy-agent.sh",
                  dir_.file("claims/toy-agent.sh"));
    fs::create_directory_symlink(test_paths::bin_dir(), dir_.file("build/bin"));
  }

  // Runs the recipe's lines after the build line; the first failing status, or 0.
  int run_recipe(std::string* log) {
    const std::vector<std::string> lines = ci_recipe_lines();
    EXPECT_GE(lines.size(), 3u) << "README.md has no CI recipe";
    for (const std::string& line : lines) {
      if (line.find("scripts/bootstrap") != std::string::npos) continue;  // built already
      const Outcome step = shell(dir_, line);
      *log += "$ " + line + "\n" + step.out + step.err;
      if (step.status != 0) return step.status;
    }
    return 0;
  }

  ScratchDirectory dir_{"cli-ci-recipe"};
};

TEST_F(CiRecipeTest, TheReadmeRecipeRunsAsWrittenAndItsJunitValidates) {
  std::string log;
  ASSERT_EQ(run_recipe(&log), 0) << log;
  EXPECT_NE(log.find("toy-growth: registered"), std::string::npos) << log;
  ASSERT_TRUE(fs::exists(dir_.file("claims-junit.xml"))) << log;
  if (std::system("command -v xmllint >/dev/null 2>&1") == 0) {
    const Outcome check = shell(dir_, "xmllint --noout --schema '" + test_paths::source_dir() +
                                          "/tests/cli/testdata/junit.xsd' claims-junit.xml");
    EXPECT_EQ(check.status, 0) << check.err;
  } else {
    ADD_FAILURE() << "xmllint (Debian libxml2-utils) is not installed";
  }
  const Outcome parsed = shell(dir_, "python3 '" + test_paths::source_dir() +
                                         "/tests/cli/testdata/junit_summary.py' claims-junit.xml");
  EXPECT_NE(parsed.out.find("toy-growth PASS"), std::string::npos) << parsed.out << parsed.err;
  // A second run of the same job: nothing to do, still green.
  log.clear();
  EXPECT_EQ(run_recipe(&log), 0) << log;
}

TEST_F(CiRecipeTest, TheRecipeFailsOnAnEditedLedger) {
  std::string log;
  ASSERT_EQ(run_recipe(&log), 0) << log;
  const Outcome edit = edit_ledger_behind_trigger(
      dir_, "claims.db", "UPDATE entries SET time = '2020-01-01T00:00:00.000000Z' WHERE seq = 1");
  ASSERT_EQ(edit.status, 0) << edit.err;
  log.clear();
  EXPECT_NE(run_recipe(&log), 0) << log;
}

}  // namespace
}  // namespace proofline::cli_test
