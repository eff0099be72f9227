// `proofline run`'s flags are validated to their documented ranges, and SIGHUP stops a
// run like SIGTERM: the agents die with it. Before this change `--timeout 1e10` was
// accepted (and killed the agent at once: the milliseconds overflowed), `--timeout
// 1e-9` rounded to 0, no limit at all; `--jobs 0` said "Value 0 not in range"; and
// SIGHUP killed proofline but left its agents running.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"

namespace proofline {
namespace {

namespace fs = std::filesystem;

const std::string kProofline = std::string(proofline::test_paths::bin_dir()) + "/proofline";

class RunFlagsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ledger_ = dir_.file("proofline.db");
    token_ = "hup-agent-" + std::to_string(::getpid());
    // An agent that sleeps far longer than the test, named by the token.
    test_support::write_file(dir_.file("sleeper.sh"),
                             "#!/bin/sh\nexec sh -c 'sleep 300; echo late' " + token_ + "\n");
    fs::permissions(dir_.file("sleeper.sh"), fs::perms::owner_all);
    test_support::write_file(dir_.file("sleepy.json"), R"({
  "id": "sleepy", "title": "t", "statement": "s", "metrics": {"y": "series"},
  "rule": {"confirmed": "last(y) >= 2", "broken": "last(y) < 2"},
  "rebuilds": [{"agent": "./sleeper.sh", "params": {}}], "skeptics": [], "quorum": 1})");
    EXPECT_EQ(status_of("register " + dir_.file("sleepy.json")), 0);
  }

  int status_of(const std::string& arguments, std::string* err = nullptr) {
    const std::string err_file = dir_.file("stderr");
    const int raw = std::system(
        (kProofline + " " + arguments + " --ledger " + ledger_ + " >/dev/null 2>" + err_file)
            .c_str());
    if (err) *err = test_support::read_file(err_file);
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }

  bool agent_alive() {
    for (const fs::directory_entry& entry : fs::directory_iterator("/proc"))
      if (test_support::read_file(entry.path().string() + "/cmdline").find(token_) !=
          std::string::npos)
        return true;
    return false;
  }

  test_support::ScratchDirectory dir_{"proofline-run-flags"};
  std::string ledger_, token_;
};

TEST_F(RunFlagsTest, TimeoutOutsideItsRangeIsRefused) {
  for (const char* timeout : {"1e10", "1e-9", "0", "-5", "604801", "nan"}) {
    std::string err;
    EXPECT_EQ(status_of(std::string("run --all --timeout ") + timeout, &err), 2) << timeout;
    EXPECT_NE(err.find("--timeout"), std::string::npos) << err;
  }
  std::string err;
  EXPECT_EQ(status_of("run --all --timeout 0.2", &err), 1) << err;  // in range: timed out
}

TEST_F(RunFlagsTest, ZeroJobsSaysAtLeastOne) {
  std::string err;
  EXPECT_EQ(status_of("run --all --jobs 0", &err), 2);
  EXPECT_NE(err.find("must be >= 1"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line: " << err;
}

TEST_F(RunFlagsTest, SighupStopsTheRunAndItsAgents) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string ledger = "--ledger=" + ledger_;
    ::execl(kProofline.c_str(), kProofline.c_str(), "run", "--all", ledger.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!agent_alive() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(agent_alive()) << "the agent never started";
  ::kill(pid, SIGHUP);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "proofline died of the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGHUP);
  EXPECT_FALSE(agent_alive()) << "the agent outlived the SIGHUP";
}

}  // namespace
}  // namespace proofline
