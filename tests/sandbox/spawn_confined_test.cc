// spawn_confined() on the real kernel: what a confined /bin/sh can and cannot do.
// Each test runs a shell command confined and reads what it printed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "sandbox/sandbox.h"
#include "support/scratch_directory.h"

namespace proofline::sandbox {
namespace {

namespace fs = std::filesystem;

struct Ran {
  int status = -1;
  std::string out;
};

class SpawnConfinedTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!probe().usable()) GTEST_SKIP() << probe().problem;
    root_ = fs::canonical(dir_.path()).string();
    fs::create_directories(root_ + "/work");
    test_support::write_file(root_ + "/secret", "SECRET");
    test_support::write_file(root_ + "/public", "PUBLIC");
    policy_.readable = readable_roots({root_ + "/secret", root_ + "/work", "/dev"});
    policy_.read_write = {root_ + "/work"};
  }

  Ran sh(const std::string& script) {
    int out[2];
    EXPECT_EQ(::pipe2(out, O_CLOEXEC), 0);
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    SpawnRequest request;
    request.executable = "/bin/sh";
    request.argv = {"sh", "-c", script};
    request.environment = allowlisted_environment(root_ + "/work");
    request.working_directory = root_ + "/work";
    request.stdin_fd = null_fd;
    request.stdout_fd = out[1];
    request.stderr_fd = out[1];
    request.policy = &policy_;
    std::string error;
    int status_fd = -1;
    const pid_t pid = spawn_confined(request, &status_fd, &error);
    ::close(out[1]);
    ::close(null_fd);
    Ran ran;
    char buffer[4096];
    ssize_t n;
    while ((n = ::read(out[0], buffer, sizeof buffer)) > 0) ran.out.append(buffer, n);
    ::close(out[0]);
    EXPECT_GT(pid, 0) << error;
    int status = 0;
    if (pid > 0) ::waitpid(pid, &status, 0);
    // The reaper exits 0; the agent's own status comes through the pipe.
    EXPECT_TRUE(pid <= 0 || read_agent_status(status_fd, &status));
    if (status_fd >= 0) ::close(status_fd);
    ran.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return ran;
  }

  test_support::ScratchDirectory dir_{"proofline-spawn"};
  std::string root_;
  Policy policy_;
};

TEST_F(SpawnConfinedTest, ReadsTheReadableFileButNotTheProtectedOneBesideIt) {
  EXPECT_EQ(sh("cat " + root_ + "/public").out, "PUBLIC");
  const Ran secret = sh("cat " + root_ + "/secret || echo refused");
  EXPECT_EQ(secret.out.find("SECRET"), std::string::npos) << secret.out;
  EXPECT_NE(secret.out.find("refused"), std::string::npos) << secret.out;
}

TEST_F(SpawnConfinedTest, WritesOnlyInItsWorkDirectory) {
  EXPECT_EQ(sh("echo ok > " + root_ + "/work/f && cat " + root_ + "/work/f").out, "ok\n");
  sh("echo HOSTILE >> " + root_ + "/public; : > " + root_ + "/new");
  EXPECT_EQ(test_support::read_file(root_ + "/public"), "PUBLIC");
  EXPECT_FALSE(fs::exists(root_ + "/new"));
}

TEST_F(SpawnConfinedTest, RunsUnderItsNamespacesReaperAndUnprivileged) {
  const Ran ran = sh("echo $$; id -u; grep CapEff /proc/self/status");
  EXPECT_EQ(ran.out.substr(0, 2), "2\n") << ran.out;  // PID 1 is the reaper
  EXPECT_EQ(ran.out.find("\n0\n"), std::string::npos) << "runs as uid 0: " << ran.out;
}

TEST_F(SpawnConfinedTest, ReachesTheHarmlessDevicesButNoOtherEntryOfDev) {
  const Ran ran =
      sh("cat /dev/null && echo null-ok; head -c 1 /dev/urandom >/dev/null && "
         "echo urandom-ok; ls /dev/ >/dev/null 2>&1 || echo dev-refused");
  EXPECT_NE(ran.out.find("null-ok"), std::string::npos) << ran.out;
  EXPECT_NE(ran.out.find("urandom-ok"), std::string::npos) << ran.out;
  EXPECT_NE(ran.out.find("dev-refused"), std::string::npos) << ran.out;
}

TEST_F(SpawnConfinedTest, SignalsReachTheAgentAsAnyProcess) {
  // As a namespace's init, sh would survive its own SIGTERM; as PID 2 it dies of it.
  EXPECT_EQ(sh("kill -TERM $$; echo survived").status, 128 + SIGTERM);
  EXPECT_EQ(sh("exit 7").status, 7);
}

TEST_F(SpawnConfinedTest, MissingExecutableIsAnErrorNotAChild) {
  SpawnRequest request;
  request.executable = root_ + "/no-such-agent";
  request.argv = {request.executable};
  request.working_directory = root_ + "/work";
  request.stdin_fd = request.stdout_fd = request.stderr_fd = 2;
  request.policy = &policy_;
  std::string error;
  int status_fd = -1;
  EXPECT_EQ(spawn_confined(request, &status_fd, &error), -1);
  EXPECT_NE(error.find("cannot execute"), std::string::npos) << error;
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;
}

}  // namespace
}  // namespace proofline::sandbox
