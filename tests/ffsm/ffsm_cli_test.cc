// The ffsm study commands as a user runs them: exit status, one-line errors, JSON.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/build_paths.h"

namespace {

struct CommandRun {
  int status = -1;
  std::string out;
};

// Runs `arguments` through /bin/sh with stderr folded into stdout or dropped.
CommandRun run_ffsm(const std::string& arguments, bool with_stderr) {
  const std::string command = std::string(proofline::test_paths::bin_dir()) + "/ffsm " + arguments +
                              (with_stderr ? " 2>&1" : " 2>/dev/null");
  CommandRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.out.append(buffer.data(), n);
  const int raw = ::pclose(pipe);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return run;
}

void expect_one_line_error(const std::string& arguments, const std::string& mentions) {
  const CommandRun run = run_ffsm(arguments, true);
  EXPECT_EQ(run.status, 2) << arguments << "\n" << run.out;
  ASSERT_FALSE(run.out.empty());
  EXPECT_EQ(run.out.find('\n'), run.out.size() - 1) << run.out;
  EXPECT_NE(run.out.find(mentions), std::string::npos) << run.out;
}

TEST(FfsmSweepCommand, BadInputIsOneLineAndExitStatusTwo) {
  expect_one_line_error("sweep --study nope", "--study");
  expect_one_line_error("sweep --study fixed-bend --alpha 1,0", "--alpha");
  expect_one_line_error("sweep --study fixed-bend --alpha nan", "--alpha");
  expect_one_line_error("sweep --study fixed-bend --alpha -1.5", "--alpha");
  expect_one_line_error("sweep --study neutral --laws linear,quadratic", "--laws");
  expect_one_line_error("sweep --study fixed-bend --law heavy", "--law");
}

TEST(FfsmSweepCommand, JsonOutputHasOneRowPerAlphaAndWritesThePlot) {
  const std::string plot = ::testing::TempDir() + "/ffsm_cli_test_plot.svg";
  std::filesystem::remove(plot);
  const CommandRun run =
      run_ffsm("sweep --study fixed-bend --alpha 1,1.5,2 --json --plot " + plot, false);
  ASSERT_EQ(run.status, 0);
  const nlohmann::json doc = nlohmann::json::parse(run.out);
  EXPECT_EQ(doc.at("study"), "fixed-bend");
  EXPECT_EQ(doc.at("rows").size(), 3u);
  EXPECT_TRUE(std::filesystem::exists(plot));
}

TEST(FfsmIkCommand, UnreachablePoseExitsOneWithReasons) {
  const CommandRun run = run_ffsm("ik --pose 3,0,0,1,0,0,0 --json", false);
  EXPECT_EQ(run.status, 1);
  const nlohmann::json doc = nlohmann::json::parse(run.out);
  EXPECT_FALSE(doc.at("numerical").at("converged").get<bool>());
  for (const auto& branch : doc.at("closed_form").at("branches")) {
    EXPECT_FALSE(branch.at("valid").get<bool>());
    EXPECT_FALSE(branch.at("reason").get<std::string>().empty());
  }
}

TEST(FfsmFactorizeCommand, DefaultModelFactorizesAndExitsZero) {
  const CommandRun run = run_ffsm("factorize --json --alpha 1,2", false);
  ASSERT_EQ(run.status, 0);
  EXPECT_TRUE(nlohmann::json::parse(run.out).at("holds").get<bool>());
}

}  // namespace
