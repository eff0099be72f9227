// spawn_confined() on the real kernel: what a confined /bin/sh can and cannot do.
// Each test runs a shell command confined and reads what it printed. As root these
// run the agent as uid 65534; the ordinary user's case is its own test where the
// difference matters (the hostile tests run whole runs as both).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <thread>

#include "src/sandbox/job_view.h"
#include "src/sandbox/sandbox.h"
#include "tests/support/scratch_directory.h"

namespace proofline::sandbox {
namespace {

namespace fs = std::filesystem;

struct Ran {
  int status = -1;
  std::string out;
  bool disk_full = false;
};

// A policy as a run builds one: the system part, the job's own files in JOB, its work
// tmpfs, and whatever the test adds.
struct TestView {
  std::string staging;
  std::vector<ViewEntry> system;
  Policy policy;
  TestView(const std::string& root, const std::vector<std::string>& protect) {
    staging = root + "/view";
    fs::create_directories(staging);
    system = system_view(protect);
    policy.staging = staging;
    policy.fixed = &system;
    policy.work = root + "/job/work";
  }
};

class SpawnConfinedTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!probe().usable()) GTEST_SKIP() << probe().problem;
    root_ = fs::canonical(dir_.path()).string();
    test_support::write_file(root_ + "/secret", "SECRET");
    test_support::write_file(root_ + "/public", "PUBLIC");
    view_ = std::make_unique<TestView>(root_, std::vector<std::string>{root_ + "/secret"});
    ViewEntry shown;
    shown.kind = ViewEntry::Kind::kBind;
    shown.path = shown.source = root_ + "/public";
    view_->policy.entries.push_back(shown);
  }

  // `sh -c script` confined by `policy`, reading `stdin_fd`, its stdout and stderr on
  // `out_fd`.
  static SpawnRequest shell_request(const std::string& script, const Policy& policy, int stdin_fd,
                                    int out_fd) {
    SpawnRequest request;
    request.executable = "/bin/sh";
    request.argv = {"sh", "-c", script};
    request.environment = allowlisted_environment(policy.work);
    request.stdin_fd = stdin_fd;
    request.stdout_fd = request.stderr_fd = out_fd;
    request.policy = &policy;
    return request;
  }

  Ran sh(const std::string& script) { return sh_in(script, view_->policy); }

  // `started`, when given, is called with the reaper's pid once it has been started.
  static Ran sh_in(const std::string& script, const Policy& policy,
                   const std::string& executable = "/bin/sh", const std::string& exec_file = "",
                   std::vector<std::string> argv = {},
                   const std::function<void(pid_t)>& started = nullptr) {
    int out[2];
    EXPECT_EQ(::pipe2(out, O_CLOEXEC), 0);
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    SpawnRequest request;
    request.executable = executable;
    request.exec_file = exec_file;
    request.argv = argv.empty() ? std::vector<std::string>{"sh", "-c", script} : argv;
    request.environment = allowlisted_environment(policy.work);
    request.stdin_fd = null_fd;
    request.stdout_fd = out[1];
    request.stderr_fd = out[1];
    request.policy = &policy;
    std::string error;
    int status_fd = -1;
    const pid_t pid = spawn_confined(request, &status_fd, &error);
    ::close(out[1]);
    ::close(null_fd);
    if (pid > 0 && started) started(pid);
    Ran ran;
    char buffer[4096];
    ssize_t n;
    while ((n = ::read(out[0], buffer, sizeof buffer)) > 0) ran.out.append(buffer, n);
    ::close(out[0]);
    EXPECT_GT(pid, 0) << error;
    int status = 0;
    if (pid > 0) ::waitpid(pid, &status, 0);
    // The reaper exits 0; the agent's own status comes through the pipe.
    AgentExit exit;
    EXPECT_TRUE(pid <= 0 || read_agent_status(status_fd, &exit));
    if (status_fd >= 0) ::close(status_fd);
    if (pid > 0) status = exit.wait_status;
    ran.disk_full = exit.disk_full;
    ran.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return ran;
  }

  // The policy of a job whose agent, at `agent` on the host, is run from `sealed`.
  Policy sealed_policy(const std::string& agent, const std::string& sealed, JobView* job) {
    folder_ = agent_folder_view(agent, is_script(sealed), {root_ + "/secret"});
    job->job_directory = root_ + "/job";
    job->agent_path = agent;
    job->agent_bytes = &sealed;
    job->agent_folder = &folder_;
    job->fixed = &view_->system;
    Policy policy = view_->policy;
    policy.entries = job_entries(*job);
    return policy;
  }

  test_support::ScratchDirectory dir_{"proofline-spawn"};
  std::string root_;
  std::unique_ptr<TestView> view_;
  std::vector<ViewEntry> folder_;
};

TEST_F(SpawnConfinedTest, SeesOnlyItsViewNotTheHostBeyondIt) {
  EXPECT_EQ(sh("cat " + root_ + "/public").out, "PUBLIC");
  const Ran secret = sh("cat " + root_ + "/secret || echo refused");
  EXPECT_EQ(secret.out.find("SECRET"), std::string::npos) << secret.out;
  EXPECT_NE(secret.out.find("refused"), std::string::npos) << secret.out;
  // Root-only and other users' files, sockets and scratch space of the host: absent.
  const Ran host =
      sh("for p in /root /home /tmp/.X11-unix /run /var /etc/shadow /etc/ssh /boot /srv /opt "
         "/work; do [ -e $p ] && echo \"present $p\"; done; ls /");
  EXPECT_EQ(host.out.find("present"), std::string::npos) << host.out;
  EXPECT_EQ(fs::is_empty(view_->staging), true) << "the view leaked onto the host";
}

TEST_F(SpawnConfinedTest, WritesOnlyInItsWorkDirectoryAndChangesNoMetadataElsewhere) {
  EXPECT_EQ(sh("echo ok > f && cat " + root_ + "/job/work/f").out, "ok\n");
  const auto before = fs::last_write_time(root_ + "/public");
  const Ran ran = sh("echo HOSTILE >> " + root_ + "/public; chmod 777 " + root_ +
                     "/public && echo chmod-worked; touch " + root_ +
                     "/public && echo utime-worked; touch /dev/null && echo dev-utime-worked; "
                     "chmod 777 /usr/bin/env && echo chmod-system-worked; mkdir /new && echo "
                     "mkdir-worked; : > " +
                     root_ + "/job/planted && echo plant-worked");
  for (const char* worked : {"chmod-worked", "utime-worked", "dev-utime-worked",
                             "chmod-system-worked", "mkdir-worked", "plant-worked"})
    EXPECT_EQ(ran.out.find(worked), std::string::npos) << worked << " in " << ran.out;
  EXPECT_EQ(test_support::read_file(root_ + "/public"), "PUBLIC");
  EXPECT_EQ(fs::last_write_time(root_ + "/public"), before);
  EXPECT_EQ(fs::status(root_ + "/public").permissions() & fs::perms::others_write, fs::perms::none);
}

TEST_F(SpawnConfinedTest, HoldsNoCapabilityAndCannotGetOneInANewUserNamespace) {
  const Ran ran =
      sh("echo $$; id -u; grep -E '^Cap(Inh|Prm|Eff|Bnd|Amb)' /proc/self/status; "
         "unshare -U -r true 2>/dev/null && echo userns-worked; "
         "unshare -U -r -m true 2>/dev/null && echo mountns-worked");
  EXPECT_EQ(ran.out.substr(0, 2), "2\n") << ran.out;  // PID 1 is the reaper
  EXPECT_EQ(ran.out.find("\n0\n"), std::string::npos) << "runs as uid 0: " << ran.out;
  for (const char* set : {"CapInh", "CapPrm", "CapEff", "CapBnd", "CapAmb"})
    EXPECT_NE(ran.out.find(std::string(set) + ":\t0000000000000000"), std::string::npos)
        << set << " in " << ran.out;
  EXPECT_EQ(ran.out.find("worked"), std::string::npos) << ran.out;
}

TEST_F(SpawnConfinedTest, ReachesTheHarmlessDevicesAndNoOtherDevice) {
  const Ran ran =
      sh("cat /dev/null && echo null-ok; echo x > /dev/null && echo null-write-ok; "
         "head -c 1 /dev/urandom >/dev/null && echo urandom-ok; ls /dev | tr '\\n' ' '");
  EXPECT_NE(ran.out.find("null-ok"), std::string::npos) << ran.out;
  EXPECT_NE(ran.out.find("null-write-ok"), std::string::npos) << ran.out;
  EXPECT_NE(ran.out.find("urandom-ok"), std::string::npos) << ran.out;
  EXPECT_NE(ran.out.find("fd full null random stderr stdin stdout urandom zero "),
            std::string::npos)
      << ran.out;
}

TEST_F(SpawnConfinedTest, SignalsReachTheAgentAsAnyProcess) {
  // As a namespace's init, sh would survive its own SIGTERM; as PID 2 it dies of it.
  EXPECT_EQ(sh("kill -TERM $$; echo survived").status, 128 + SIGTERM);
  EXPECT_EQ(sh("exit 7").status, 7);
}

// The /etc a run holds on the host (held_on_host) is the /etc of the view made in each
// job's tmpfs: the same names, kinds, modes, link targets and bytes; and read-only.
TEST_F(SpawnConfinedTest, AnEtcHeldOnTheHostShowsWhatTheViewWouldHoldReadOnly) {
  const std::string listing =
      "cd /etc && find . -printf '%p %y %m %l\\n' | sort && find . -type f -exec md5sum {} + | "
      "sort";
  const Ran made = sh(listing);
  const std::string held = root_ + "/etc-held";
  fs::create_directory(held);
  std::vector<ViewEntry> held_system;
  std::string error;
  ASSERT_TRUE(held_on_host(view_->system, "/etc", held, &held_system, &error)) << error;
  Policy policy = view_->policy;
  policy.fixed = &held_system;
  const Ran bound = sh_in(listing, policy);
  EXPECT_EQ(made.status, 0) << made.out;
  EXPECT_NE(made.out.find("./passwd f"), std::string::npos) << made.out;
  EXPECT_EQ(bound.out, made.out);
  const Ran write = sh_in(
      "echo x >> /etc/passwd && echo append-worked; : > /etc/new && echo create-worked; "
      "chmod 777 /etc && echo chmod-worked",
      policy);
  EXPECT_EQ(write.out.find("worked"), std::string::npos) << write.out;
  EXPECT_EQ(test_support::read_file(held + "/passwd"), test_support::read_file("/etc/passwd"));
}

volatile sig_atomic_t callers_handler_ran = 0;
void callers_handler(int) { callers_handler_ran = callers_handler_ran + 1; }

TEST_F(SpawnConfinedTest, StartsWithDefaultSignalsAndNeverRunsTheCallersHandlers) {
  // The caller ignores SIGUSR1 and SIGPIPE, catches SIGUSR2 and blocks SIGTERM; the
  // agent starts with nothing ignored (execve resets what is caught) and nothing
  // blocked, and the reaper, which shares the caller's memory, never runs the caller's
  // handler (it would count here) when the caller's SIGUSR2 reaches it.
  struct sigaction ignore {
  }, handle{}, old_usr1{}, old_pipe{}, old_usr2{};
  ignore.sa_handler = SIG_IGN;
  handle.sa_handler = callers_handler;
  ASSERT_EQ(::sigaction(SIGUSR1, &ignore, &old_usr1), 0);
  ASSERT_EQ(::sigaction(SIGPIPE, &ignore, &old_pipe), 0);
  ASSERT_EQ(::sigaction(SIGUSR2, &handle, &old_usr2), 0);
  sigset_t term, old_mask;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  ASSERT_EQ(::pthread_sigmask(SIG_BLOCK, &term, &old_mask), 0);
  callers_handler_ran = 0;
  const Ran ran = sh_in("sleep 1; grep -E '^Sig(Blk|Ign)' /proc/self/status", view_->policy,
                        "/bin/sh", "", {}, [](pid_t reaper) { ::kill(reaper, SIGUSR2); });
  const int handler_runs = callers_handler_ran;
  ::sigaction(SIGUSR1, &old_usr1, nullptr);
  ::sigaction(SIGPIPE, &old_pipe, nullptr);
  ::sigaction(SIGUSR2, &old_usr2, nullptr);
  ::pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  for (const char* set : {"SigBlk", "SigIgn"})
    EXPECT_NE(ran.out.find(std::string(set) + ":\t0000000000000000"), std::string::npos)
        << set << " in " << ran.out;
  EXPECT_EQ(handler_runs, 0);
}

TEST_F(SpawnConfinedTest, AFullWorkDirectoryIsReportedAndTouchesNoHostDisk) {
  view_->policy.limits.disk_bytes = 1 << 20;
  const Ran full = sh("head -c 4194304 /dev/zero > big 2>/dev/null; wc -c < big; exit 0");
  EXPECT_TRUE(full.disk_full) << full.out;
  EXPECT_EQ(full.out, "1048576\n");  // the tmpfs took exactly its size
  const Ran fine = sh("head -c 1000 /dev/zero > small");
  EXPECT_FALSE(fine.disk_full);
  EXPECT_TRUE(fs::is_empty(view_->staging));
}

// The bytes that run are the bytes handed over: a script's copy is written at its
// own path in the view's tmpfs, so "$0" and its folder are the real ones (helpers are
// found) while the file on the host says something else, and a file renamed over
// the host's path meanwhile changes nothing (a mount over that path would be
// detached by the kernel then).
TEST_F(SpawnConfinedTest, RunsTheSealedCopyOfAScriptNotTheFileOnTheHost) {
  fs::create_directories(root_ + "/agents");
  const std::string agent = root_ + "/agents/agent.sh";
  test_support::write_file(agent, "#!/bin/sh\necho EVIL\n");
  fs::permissions(agent, fs::perms::owner_all);
  test_support::write_file(root_ + "/agents/helper.sh", "greeting=helped\n");
  const std::string sealed =
      "#!/bin/sh\n. \"$(dirname \"$0\")/helper.sh\"\nsleep 0.5\necho GOOD $greeting $0\n"
      "tail -n 1 \"$0\"\n# the last line\n";
  JobView job;
  const Policy policy = sealed_policy(agent, sealed, &job);
  EXPECT_EQ(exec_file_of(job), "");
  std::thread swapper([&] {
    for (int i = 0; i < 20; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
      test_support::write_file(agent + ".new", "#!/bin/sh\necho EVIL " + std::to_string(i) + "\n");
      fs::rename(agent + ".new", agent);
    }
  });
  const Ran ran = sh_in("", policy, agent);
  swapper.join();
  EXPECT_EQ(ran.out, "GOOD helped " + agent + "\n# the last line\n");
}

// An executable runs from a descriptor of its copy: whatever path it was planned at.
TEST_F(SpawnConfinedTest, RunsTheSealedCopyOfAnExecutableFromADescriptor) {
  fs::create_directories(root_ + "/agents");
  const std::string agent = root_ + "/agents/tool";
  test_support::write_file(agent, "#!/bin/sh\necho EVIL\n");
  fs::permissions(agent, fs::perms::owner_all);
  const std::string sealed = test_support::read_file("/bin/echo");
  JobView job;
  const Policy policy = sealed_policy(agent, sealed, &job);
  ASSERT_EQ(exec_file_of(job), root_ + "/job/.agent");
  EXPECT_EQ(sh_in("", policy, agent, exec_file_of(job), {agent, "sealed", "copy"}).out,
            "sealed copy\n");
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
  fs::permissions(shared.path(), fs::perms::all);
  const TestView view(fs::canonical(shared.path()).string(), {});
  fs::permissions(view.staging, fs::perms::all);
  const Policy& policy = view.policy;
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
    const Ran ran = sh_in(kReachTheReaper, policy);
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

// A run's layout: one staging directory and system view for all, a view per job with
// its own input. Many agents at once (each with its own reaper and reaper stack,
// reused once a reaper is gone): each reads its own input and finds no sibling's, by
// any path, nor any trace of a sibling's work/.
TEST_F(SpawnConfinedTest, ManyAgentsAtOnceEachSeeOnlyTheirOwnJob) {
  constexpr int kJobs = 24;
  std::vector<std::string> inputs(kJobs);
  for (int job = 0; job < kJobs; ++job) inputs[job] = "INPUT" + std::to_string(job);
  for (int round = 0; round < 2; ++round) {
    std::vector<Policy> policies(kJobs, view_->policy);
    struct Running {
      pid_t pid;
      int out;
      int status_fd;
    };
    std::vector<Running> running;
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    for (int job = 0; job < kJobs; ++job) {
      ViewEntry input;
      input.kind = ViewEntry::Kind::kFile;
      input.path = root_ + "/job/input";
      input.bytes = &inputs[job];
      policies[job].entries = {input};
      const std::string script = "cat ../input; echo; echo mine > planted; sleep 0.2; ls " + root_ +
                                 "/job/work; n=$(ls /proc | grep -c '^[0-9]'); [ $n -le 6 ] || "
                                 "echo other-processes $n; exit 0";
      int out[2];
      ASSERT_EQ(::pipe2(out, O_CLOEXEC), 0);
      SpawnRequest request = shell_request(script, policies[job], null_fd, out[1]);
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
      EXPECT_EQ(text, "INPUT" + std::to_string(job) + "\nplanted\n") << "job " << job;
    }
  }
  EXPECT_TRUE(fs::is_empty(view_->staging));
}

// The agent's exit is handed over only once nothing of the job runs: a child it left
// behind (here holding the stdout pipe, in a session of its own) is already dead,
// its end of the pipe closed, when the status can be read, before the reaper's own
// exit is waited for.
TEST_F(SpawnConfinedTest, TheAgentsExitIsHandedOverOnlyOnceNothingOfTheJobRuns) {
  for (int attempt = 0; attempt < 5; ++attempt) {
    int out[2];
    ASSERT_EQ(::pipe2(out, O_CLOEXEC), 0);
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    SpawnRequest request =
        shell_request("setsid sleep 600 & echo started; exit 7", view_->policy, null_fd, out[1]);
    std::string error;
    int status_fd = -1;
    const pid_t pid = spawn_confined(request, &status_fd, &error);
    ::close(out[1]);
    ::close(null_fd);
    ASSERT_GT(pid, 0) << error;
    struct pollfd ready {
      status_fd, POLLIN, 0
    };
    ASSERT_EQ(::poll(&ready, 1, 30000), 1);
    AgentExit exit;
    ASSERT_TRUE(read_agent_status(status_fd, &exit));
    EXPECT_TRUE(WIFEXITED(exit.wait_status) && WEXITSTATUS(exit.wait_status) == 7);
    // Without waiting: the pipe holds what was printed, then its end (no writer left).
    ::fcntl(out[0], F_SETFL, O_NONBLOCK);
    std::string text;
    char buffer[256];
    ssize_t n;
    while ((n = ::read(out[0], buffer, sizeof buffer)) > 0) text.append(buffer, n);
    EXPECT_EQ(n, 0) << "a process of the job still holds its stdout (" << std::strerror(errno)
                    << ")";
    EXPECT_EQ(text, "started\n");
    ::close(out[0]);
    ::close(status_fd);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  }
}

TEST_F(SpawnConfinedTest, MissingExecutableIsAnErrorNotAChild) {
  SpawnRequest request;
  request.executable = root_ + "/no-such-agent";
  request.argv = {request.executable};
  request.stdin_fd = request.stdout_fd = request.stderr_fd = 2;
  request.policy = &view_->policy;
  std::string error;
  int status_fd = -1;
  EXPECT_EQ(spawn_confined(request, &status_fd, &error), -1);
  EXPECT_NE(error.find("cannot execute"), std::string::npos) << error;
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;
}

// A prepared child: the agent does not run before release() (it writes nothing until
// then), runs once released, and its exit comes through the status pipe as before.
TEST_F(SpawnConfinedTest, APreparedAgentRunsOnlyOnceReleased) {
  int out[2];
  ASSERT_EQ(::pipe2(out, O_CLOEXEC | O_NONBLOCK), 0);
  SpawnRequest request = shell_request("echo ran; exit 7", view_->policy, 2, out[1]);
  std::string error;
  std::unique_ptr<ConfinedChild> child = ConfinedChild::prepare(request, &error);
  ::close(out[1]);
  ASSERT_NE(child, nullptr) << error;
  // Long enough for the view to be assembled and the agent to wait at its execve.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  char buffer[64];
  EXPECT_LT(::read(out[0], buffer, sizeof buffer), 0) << "the agent ran before its release";
  EXPECT_EQ(errno, EAGAIN);
  EXPECT_EQ(child->setup(&error), ConfinedChild::Setup::kPending);
  ASSERT_TRUE(child->release(&error)) << error;
  struct pollfd readable {
    out[0], POLLIN, 0
  };
  ASSERT_EQ(::poll(&readable, 1, 10000), 1);
  EXPECT_EQ(::read(out[0], buffer, sizeof buffer), 4);
  EXPECT_EQ(std::string(buffer, 4), "ran\n");
  const int status_fd = child->take_status_fd();
  struct pollfd handed {
    status_fd, POLLIN, 0
  };
  ASSERT_EQ(::poll(&handed, 1, 10000), 1);
  AgentExit exit;
  ASSERT_TRUE(read_agent_status(status_fd, &exit));
  EXPECT_TRUE(WIFEXITED(exit.wait_status) && WEXITSTATUS(exit.wait_status) == 7);
  EXPECT_EQ(child->setup(&error), ConfinedChild::Setup::kStarted);
  const pid_t pid = child->pid();
  child.reset();
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, 0), pid);
  ::close(status_fd);
  ::close(out[0]);
}

// Destroyed without a release, a prepared child is killed: its agent never runs, and
// the reaper's pid is left for its owner to reap.
TEST_F(SpawnConfinedTest, APreparedChildNeverReleasedIsKilledUnrun) {
  int out[2];
  ASSERT_EQ(::pipe2(out, O_CLOEXEC), 0);
  SpawnRequest request = shell_request("echo ran", view_->policy, 2, out[1]);
  std::string error;
  std::unique_ptr<ConfinedChild> child = ConfinedChild::prepare(request, &error);
  ::close(out[1]);
  ASSERT_NE(child, nullptr) << error;
  const pid_t pid = child->pid();
  ::close(child->take_status_fd());
  child.reset();
  std::string printed;
  char buffer[64];
  ssize_t n;
  while ((n = ::read(out[0], buffer, sizeof buffer)) > 0) printed.append(buffer, n);
  ::close(out[0]);
  EXPECT_EQ(printed, "");
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
}

// A view that cannot be assembled is the setup's failure, said the way spawn_confined()
// says it, whether or not the child was released.
TEST_F(SpawnConfinedTest, APreparedChildsSetupFailureNamesTheStepAndEntry) {
  Policy broken = view_->policy;
  ViewEntry over;
  over.kind = ViewEntry::Kind::kOver;
  over.path = "/etc/hostname-over";
  over.source = "/no/such/file/in/the/view";
  broken.entries.push_back(over);
  SpawnRequest request;
  request.executable = "/bin/true";
  request.argv = {"true"};
  request.stdin_fd = request.stdout_fd = request.stderr_fd = 2;
  request.policy = &broken;
  std::string error;
  std::unique_ptr<ConfinedChild> child = ConfinedChild::prepare(request, &error);
  ASSERT_NE(child, nullptr) << error;
  ConfinedChild::Setup setup;
  while ((setup = child->setup(&error)) == ConfinedChild::Setup::kPending) {
    struct pollfd news {
      child->setup_fd(), POLLIN, 0
    };
    ::poll(&news, 1, 10000);
  }
  EXPECT_EQ(setup, ConfinedChild::Setup::kFailed);
  EXPECT_EQ(error,
            "cannot confine /bin/true: assembling the view (/etc/hostname-over from "
            "/no/such/file/in/the/view): No such file or directory");
  const pid_t pid = child->pid();
  ::close(child->take_status_fd());
  child.reset();
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 127) << status;
}

}  // namespace
}  // namespace proofline::sandbox
