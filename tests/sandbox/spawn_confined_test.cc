// spawn_confined() on the real kernel: what a confined /bin/sh can and cannot do.
// Each test runs a shell command confined and reads what it printed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "src/sandbox/sandbox.h"
#include "tests/support/scratch_directory.h"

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

  Ran sh(const std::string& script) { return sh_in(script, policy_, root_ + "/work"); }

  static Ran sh_in(const std::string& script, const Policy& policy, const std::string& work) {
    int out[2];
    EXPECT_EQ(::pipe2(out, O_CLOEXEC), 0);
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    SpawnRequest request;
    request.executable = "/bin/sh";
    request.argv = {"sh", "-c", script};
    request.environment = allowlisted_environment(work);
    request.working_directory = work;
    request.stdin_fd = null_fd;
    request.stdout_fd = out[1];
    request.stderr_fd = out[1];
    request.policy = &policy;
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

// The reaper (the agent's parent; PID 1 of its namespace, but /proc shows the caller's
// PID namespace, so it is found by the parent pid in /proc/self/stat) shares the
// caller's memory: it is a CLONE_VM child. The agent must not open its memory,
// environment, maps or descriptors, nor signal it. Its command line (the caller's, as
// for any process) is readable: that shows the right process was probed. (Listing its
// fd directory is a matter of file modes and shows numbers only; following one is not.)
const char kReachTheReaper[] =
    "read -r stat < /proc/self/stat; set -- $stat; reaper=$4; "
    "grep -q -a sandbox_test /proc/$reaper/cmdline && echo probe-works; "
    "(exec 3</proc/$reaper/mem) 2>/dev/null && echo mem-opened; "
    "cat /proc/$reaper/environ >/dev/null 2>&1 && echo environ-read; "
    "cat /proc/$reaper/maps >/dev/null 2>&1 && echo maps-read; "
    "for fd in /proc/$reaper/fd/*; do readlink $fd >/dev/null 2>&1 && echo fd-followed; done; "
    "kill -0 1 2>/dev/null && echo signalled";

void expect_reaper_unreachable(const std::string& out) {
  for (const char* reached : {"mem-opened", "environ-read", "maps-read", "fd-followed"})
    EXPECT_EQ(out.find(reached), std::string::npos) << reached << " in: " << out;
  // Landlock scopes signals from ABI 6 on; before that PID 1's own protection applies.
  if (probe().landlock_abi >= 6) {
    EXPECT_EQ(out.find("signalled"), std::string::npos) << out;
  }
  EXPECT_NE(out.find("probe-works"), std::string::npos) << "the probe itself failed: " << out;
}

TEST_F(SpawnConfinedTest, CannotReachItsReapersMemoryDescriptorsOrSignals) {
  expect_reaper_unreachable(sh(kReachTheReaper).out);
}

// The same as an ordinary user's agent: the agent then has the reaper's uid, so only
// the reaper being outside the agent's Landlock domain keeps it out.
TEST_F(SpawnConfinedTest, CannotReachItsReaperAsAnOrdinaryUsersAgent) {
  if (::geteuid() != 0) {
    expect_reaper_unreachable(sh(kReachTheReaper).out);
    return;
  }
  // As root, become uid 65534 in a child process and confine from there.
  test_support::ScratchDirectory shared{"proofline-spawn-user"};
  const std::string work = fs::canonical(shared.path()).string() + "/work";
  fs::create_directories(work);
  fs::permissions(shared.path(), fs::perms::all);
  fs::permissions(work, fs::perms::all);
  Policy policy;
  policy.readable = readable_roots({"/dev"});
  policy.read_write = {work};
  int out[2];
  ASSERT_EQ(::pipe2(out, O_CLOEXEC), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(out[0]);
    if (::syscall(SYS_setgroups, 0, nullptr) != 0 || ::setresgid(65534, 65534, 65534) != 0 ||
        ::setresuid(65534, 65534, 65534) != 0)
      ::_exit(3);
    // As an ordinary user's process is (a uid change made this one undumpable, which
    // would keep it from writing its child's uid_map).
    if (::prctl(PR_SET_DUMPABLE, 1, 0, 0, 0) != 0) ::_exit(3);
    const Ran ran = sh_in(kReachTheReaper, policy, work);
    const std::string text = ran.out.empty() ? "(no output)" : ran.out;
    if (::write(out[1], text.data(), text.size()) < 0) ::_exit(4);
    ::_exit(0);  // what it printed is the verdict (the last probe fails, so does sh)
  }
  ::close(out[1]);
  std::string text;
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(out[0], buffer, sizeof buffer)) > 0) text.append(buffer, n);
  ::close(out[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "the uid-65534 child failed (" << status << "): " << text;
  expect_reaper_unreachable(text);
}

// A run's layout: one protected run directory, a directory per job granted back
// read-only with its work/ read-write, the read grants computed and opened once. Many
// agents at once (each with its own reaper and reaper stack, reused once a reaper is
// gone): each reads its own input, and neither reads nor writes any sibling's.
TEST_F(SpawnConfinedTest, ManyAgentsAtOnceEachReachOnlyTheirOwnJobDirectory) {
  constexpr int kJobs = 24;
  const std::string run = root_ + "/run";
  std::vector<std::string> protect = {run, root_ + "/secret"};
  for (const std::string& path : always_protected()) protect.push_back(path);
  for (int job = 0; job < kJobs; ++job) {
    fs::create_directories(run + "/" + std::to_string(job) + "/work");
    test_support::write_file(run + "/" + std::to_string(job) + "/input",
                             "INPUT" + std::to_string(job));
  }
  Policy base;
  base.readable = readable_roots(protect);
  const OpenedGrants opened(base.readable);
  base.readable_opened = &opened;
  for (int round = 0; round < 2; ++round) {
    std::vector<Policy> policies(kJobs, base);
    struct Running {
      pid_t pid;
      int out;
      int status_fd;
    };
    std::vector<Running> running;
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    for (int job = 0; job < kJobs; ++job) {
      const std::string mine = run + "/" + std::to_string(job);
      policies[job].read_only = {mine};
      policies[job].read_write = {mine + "/work"};
      // Its own input; then every sibling's input and work/, by relative and absolute path.
      const std::string script =
          "cat ../input; echo; sleep 0.2; "
          "for d in " +
          run + "/*; do [ \"$d\" = " + mine +
          " ] && continue; "
          "cat $d/input 2>/dev/null && echo \" read $d\"; "
          "ls $d >/dev/null 2>&1 && echo \"listed $d\"; "
          "echo x 2>/dev/null > $d/work/planted && echo \"wrote $d\"; "
          "echo x 2>/dev/null > $d/planted && echo \"wrote $d\"; done; "
          "echo x > planted-here && echo own-work-ok";
      int out[2];
      ASSERT_EQ(::pipe2(out, O_CLOEXEC), 0);
      SpawnRequest request;
      request.executable = "/bin/sh";
      request.argv = {"sh", "-c", script};
      request.environment = allowlisted_environment(mine + "/work");
      request.working_directory = mine + "/work";
      request.stdin_fd = null_fd;
      request.stdout_fd = request.stderr_fd = out[1];
      request.policy = &policies[job];
      std::string error;
      int status_fd = -1;
      const pid_t pid = spawn_confined(request, &status_fd, &error);
      ::close(out[1]);
      ASSERT_GT(pid, 0) << error;
      running.push_back({pid, out[0], status_fd});
    }
    ::close(null_fd);
    for (int job = 0; job < kJobs; ++job) {
      std::string text;
      char buffer[4096];
      ssize_t n;
      while ((n = ::read(running[job].out, buffer, sizeof buffer)) > 0) text.append(buffer, n);
      ::close(running[job].out);
      int status = 0;
      ::waitpid(running[job].pid, &status, 0);
      ::close(running[job].status_fd);
      EXPECT_EQ(text, "INPUT" + std::to_string(job) + "\nown-work-ok\n") << "job " << job;
    }
    for (int job = 0; job < kJobs; ++job) {
      const std::string mine = run + "/" + std::to_string(job);
      EXPECT_FALSE(fs::exists(mine + "/planted")) << mine;
      EXPECT_FALSE(fs::exists(mine + "/work/planted")) << mine;
      EXPECT_TRUE(fs::exists(mine + "/work/planted-here")) << mine;
    }
  }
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
