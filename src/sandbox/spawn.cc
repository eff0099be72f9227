// spawn_confined(): clone into fresh user and PID namespaces, set up, execve.
#include <fcntl.h>
#include <linux/audit.h>
#include <linux/capability.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "sandbox/landlock_rules.h"
#include "sandbox/sandbox.h"

namespace proofline::sandbox {
namespace {

// The unprivileged uid and gid a root caller's agents run as ("nobody").
constexpr unsigned kNobody = 65534;

#if defined(__x86_64__)
constexpr std::uint32_t kAuditArch = AUDIT_ARCH_X86_64;
constexpr bool kHasX32 = true;
#elif defined(__aarch64__)
constexpr std::uint32_t kAuditArch = AUDIT_ARCH_AARCH64;
constexpr bool kHasX32 = false;
#else
#error "the seccomp filter knows x86_64 and aarch64 only"
#endif

// socket(2) and io_uring_setup(2) fail with EACCES; a system call of another
// architecture (i386's socketcall through int 0x80, x32) kills the process.
struct SyscallFilter {
  std::vector<sock_filter> program;
  sock_fprog fprog{};
  SyscallFilter() {
    auto statement = [&](std::uint16_t code, std::uint32_t k) {
      program.push_back(BPF_STMT(code, k));
    };
    auto jump = [&](std::uint16_t code, std::uint32_t k, std::uint8_t jt, std::uint8_t jf) {
      program.push_back(BPF_JUMP(code, k, jt, jf));
    };
    const std::uint32_t deny = SECCOMP_RET_ERRNO | (EACCES & SECCOMP_RET_DATA);
    statement(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch));
    jump(BPF_JMP | BPF_JEQ | BPF_K, kAuditArch, 1, 0);
    statement(BPF_RET | BPF_K, SECCOMP_RET_KILL_PROCESS);
    statement(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr));
    if (kHasX32) {
      jump(BPF_JMP | BPF_JGE | BPF_K, 0x40000000u, 0, 1);
      statement(BPF_RET | BPF_K, SECCOMP_RET_KILL_PROCESS);
    }
    jump(BPF_JMP | BPF_JEQ | BPF_K, SYS_socket, 2, 0);
    jump(BPF_JMP | BPF_JEQ | BPF_K, SYS_io_uring_setup, 1, 0);
    statement(BPF_RET | BPF_K, SECCOMP_RET_ALLOW);
    statement(BPF_RET | BPF_K, deny);
    fprog.len = static_cast<unsigned short>(program.size());
    fprog.filter = program.data();
  }
};

// What the child reports through the error pipe when a step fails.
struct ChildFailure {
  int step;
  int error;
};
enum Step : int {
  kStepSync = 1,
  kStepCapabilities,
  kStepCredentials,
  kStepProcessGroup,
  kStepLimits,
  kStepDirectory,
  kStepDescriptors,
  kStepNoNewPrivs,
  kStepLandlock,
  kStepSeccomp,
  kStepExec,
};
const char* step_name(int step) {
  switch (step) {
    case kStepSync:
      return "waiting for the user namespace maps";
    case kStepCapabilities:
      return "dropping capabilities";
    case kStepCredentials:
      return "switching to the unprivileged user";
    case kStepProcessGroup:
      return "setpgid";
    case kStepLimits:
      return "setrlimit";
    case kStepDirectory:
      return "chdir to the working directory";
    case kStepDescriptors:
      return "setting up stdin, stdout and stderr";
    case kStepNoNewPrivs:
      return "PR_SET_NO_NEW_PRIVS";
    case kStepLandlock:
      return "landlock_restrict_self";
    case kStepSeccomp:
      return "installing the seccomp filter";
    default:
      return "execve";
  }
}

// Everything the child needs, prepared by the parent before clone (the child
// allocates nothing).
struct ChildPlan {
  const char* executable;
  char* const* argv;
  char* const* envp;
  const char* directory;
  int stdin_fd, stdout_fd, stderr_fd;
  int sync_read, sync_write, error_write, status_write;
  int ruleset;
  bool as_nobody;
  rlimit address_space, processes, file_size, core;
  const sock_fprog* filter;
};

[[noreturn]] void child_fail(const ChildPlan& plan, int step) {
  const ChildFailure failure{step, errno};
  [[maybe_unused]] const ssize_t n = ::write(plan.error_write, &failure, sizeof failure);
  ::_exit(127);
}

// Runs in the clone child: async-signal-safe system calls only, and raw system calls
// where glibc would consult its (copied, now stale) thread list.
[[noreturn]] void child_main(const ChildPlan& plan) {
  ::close(plan.sync_write);
  char byte = 0;
  if (::read(plan.sync_read, &byte, 1) != 1) child_fail(plan, kStepSync);
  ::close(plan.sync_read);

  // Keep only CAP_DAC_OVERRIDE (root caller) or nothing in the bounding set.
  for (int cap = 0; cap <= 63; ++cap) {
    if (plan.as_nobody && cap == CAP_DAC_OVERRIDE) continue;
    if (::prctl(PR_CAPBSET_DROP, cap, 0, 0, 0) != 0 && errno != EINVAL)
      child_fail(plan, kStepCapabilities);
  }
  if (plan.as_nobody) {
    if (::prctl(PR_SET_KEEPCAPS, 1, 0, 0, 0) != 0) child_fail(plan, kStepCredentials);
    if (::syscall(SYS_setgroups, 0, nullptr) != 0 ||
        ::syscall(SYS_setresgid, kNobody, kNobody, kNobody) != 0 ||
        ::syscall(SYS_setresuid, kNobody, kNobody, kNobody) != 0)
      child_fail(plan, kStepCredentials);
    __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct data[2]{};
    data[0].effective = data[0].permitted = data[0].inheritable = 1u << CAP_DAC_OVERRIDE;
    if (::syscall(SYS_capset, &header, data) != 0 ||
        ::prctl(PR_CAP_AMBIENT, PR_CAP_AMBIENT_RAISE, CAP_DAC_OVERRIDE, 0, 0) != 0)
      child_fail(plan, kStepCredentials);
  }
  if (::setpgid(0, 0) != 0) child_fail(plan, kStepProcessGroup);

  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  for (int sig = 1; sig < NSIG; ++sig) ::sigaction(sig, &default_action, nullptr);

  if (::setrlimit(RLIMIT_AS, &plan.address_space) != 0 ||
      ::setrlimit(RLIMIT_NPROC, &plan.processes) != 0 ||
      ::setrlimit(RLIMIT_FSIZE, &plan.file_size) != 0 || ::setrlimit(RLIMIT_CORE, &plan.core) != 0)
    child_fail(plan, kStepLimits);
  if (::chdir(plan.directory) != 0) child_fail(plan, kStepDirectory);
  if (::dup2(plan.stdin_fd, 0) < 0 || ::dup2(plan.stdout_fd, 1) < 0 ||
      ::dup2(plan.stderr_fd, 2) < 0)
    child_fail(plan, kStepDescriptors);
  // Nothing of the parent's (a ledger opened without O_CLOEXEC, say) survives execve;
  // the error pipe and the ruleset stay open until then.
  if (::syscall(SYS_close_range, 3u, ~0u, 4u /* CLOSE_RANGE_CLOEXEC */) != 0)
    child_fail(plan, kStepDescriptors);
  if (::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) child_fail(plan, kStepNoNewPrivs);
  if (::syscall(SYS_landlock_restrict_self, plan.ruleset, 0) != 0) child_fail(plan, kStepLandlock);
  if (::prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, plan.filter, 0, 0) != 0)
    child_fail(plan, kStepSeccomp);

  // This process stays PID 1 of the namespace, a reaper that never execs; the agent
  // is its child, so signals reach the agent as they reach any process (a
  // namespace's init ignores those it has no handler for, abort()'s included).
  // vfork: no second copy of the page tables; the agent child only closes a
  // descriptor (its own table), execs, or reports and _exits.
  const pid_t agent = ::vfork();
  if (agent < 0) child_fail(plan, kStepExec);
  if (agent == 0) {
    ::close(plan.status_write);
    ::execve(plan.executable, plan.argv, plan.envp);
    child_fail(plan, kStepExec);
  }
  ::close(plan.error_write);
  for (int fd = 0; fd <= 2; ++fd) ::close(fd);
  for (;;) {
    int status = 0;
    const pid_t got = ::waitpid(-1, &status, 0);
    if (got < 0 && errno == EINTR) continue;
    if (got == agent || got < 0) {
      // The agent's own wait status for the parent; then the kernel kills whatever
      // is left in the namespace as this process exits.
      [[maybe_unused]] const ssize_t n = ::write(plan.status_write, &status, sizeof status);
      ::_exit(got < 0 ? 127 : 0);
    }
  }
}

rlimit limit_of(std::uint64_t value) {
  const rlim_t v = value == 0 ? RLIM_INFINITY : static_cast<rlim_t>(value);
  return rlimit{v, v};
}

bool write_proc_file(pid_t pid, const char* name, const std::string& text, std::string* error) {
  const std::string path = "/proc/" + std::to_string(pid) + "/" + name;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0 || ::write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
    *error = "cannot write " + path + ": " + std::strerror(errno);
    if (fd >= 0) ::close(fd);
    return false;
  }
  ::close(fd);
  return true;
}

std::vector<char*> pointers(const std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (const std::string& s : strings) out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

void reap(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

}  // namespace

pid_t spawn_confined(const SpawnRequest& request, int* status_fd, std::string* error) {
  const Support& support = probe();
  if (!support.usable()) {
    *error = support.problem;
    return -1;
  }
  const int ruleset = internal::create_ruleset(*request.policy, support.landlock_abi, error);
  if (ruleset < 0) return -1;
  static const SyscallFilter filter;

  const uid_t uid = ::getuid();
  const gid_t gid = ::getgid();
  const bool as_nobody = ::geteuid() == 0;
  // A root caller maps its own 0 (so that DAC_OVERRIDE covers root's files) and
  // 65534, the user the child becomes; anyone else maps just itself.
  const std::string uid_map = as_nobody ? "0 0 1\n65534 65534 1\n"
                                        : std::to_string(uid) + " " + std::to_string(uid) + " 1\n";
  const std::string gid_map = as_nobody ? "0 0 1\n65534 65534 1\n"
                                        : std::to_string(gid) + " " + std::to_string(gid) + " 1\n";

  std::vector<char*> argv = pointers(request.argv);
  std::vector<char*> envp = pointers(request.environment);
  int sync_pipe[2] = {-1, -1};
  int error_pipe[2] = {-1, -1};
  int status_pipe[2] = {-1, -1};
  if (::pipe2(sync_pipe, O_CLOEXEC) != 0 || ::pipe2(error_pipe, O_CLOEXEC) != 0 ||
      ::pipe2(status_pipe, O_CLOEXEC | O_NONBLOCK) != 0) {
    *error = std::string("cannot create pipes: ") + std::strerror(errno);
    for (int fd : {sync_pipe[0], sync_pipe[1], error_pipe[0], error_pipe[1], status_pipe[0],
                   status_pipe[1], ruleset})
      if (fd >= 0) ::close(fd);
    return -1;
  }
  const Limits& limits = request.policy->limits;
  const ChildPlan plan{request.executable.c_str(),
                       argv.data(),
                       envp.data(),
                       request.working_directory.c_str(),
                       request.stdin_fd,
                       request.stdout_fd,
                       request.stderr_fd,
                       sync_pipe[0],
                       sync_pipe[1],
                       error_pipe[1],
                       status_pipe[1],
                       ruleset,
                       as_nobody,
                       limit_of(limits.address_space_bytes),
                       limit_of(limits.max_processes),
                       limit_of(limits.file_size_bytes),
                       rlimit{0, 0},
                       &filter.fprog};

  const long pid = ::syscall(SYS_clone, CLONE_NEWUSER | CLONE_NEWPID | SIGCHLD, nullptr, nullptr,
                             nullptr, nullptr);
  if (pid == 0) child_main(plan);
  const int clone_errno = errno;
  ::close(sync_pipe[0]);
  ::close(error_pipe[1]);
  ::close(status_pipe[1]);
  ::close(ruleset);
  if (pid < 0) {
    ::close(sync_pipe[1]);
    ::close(error_pipe[0]);
    ::close(status_pipe[0]);
    *error = std::string("clone: ") + std::strerror(clone_errno);
    return -1;
  }
  const pid_t child = static_cast<pid_t>(pid);
  const bool mapped = (as_nobody || write_proc_file(child, "setgroups", "deny", error)) &&
                      write_proc_file(child, "uid_map", uid_map, error) &&
                      write_proc_file(child, "gid_map", gid_map, error);
  if (mapped) {
    const char go = 1;
    if (::write(sync_pipe[1], &go, 1) != 1) *error = "cannot release the child";
  }
  ::close(sync_pipe[1]);  // without the byte, the child exits
  ChildFailure failure{};
  ssize_t got;
  do {
    got = ::read(error_pipe[0], &failure, sizeof failure);
  } while (got < 0 && errno == EINTR);
  ::close(error_pipe[0]);
  if (!mapped || got != 0) {
    reap(child);
    ::close(status_pipe[0]);
    if (mapped) {
      if (got != static_cast<ssize_t>(sizeof failure)) {
        *error = "the confined child died during setup";
      } else if (failure.step == kStepExec) {
        *error = "cannot execute " + request.executable + " in " + request.working_directory +
                 ": " + std::strerror(failure.error);
      } else {
        *error = std::string("cannot confine ") + request.executable + ": " +
                 step_name(failure.step) + ": " + std::strerror(failure.error);
      }
    }
    return -1;
  }
  *status_fd = status_pipe[0];
  return child;
}

bool read_agent_status(int status_fd, int* wait_status) {
  int status = 0;
  if (::read(status_fd, &status, sizeof status) != static_cast<ssize_t>(sizeof status))
    return false;
  *wait_status = status;
  return true;
}

}  // namespace proofline::sandbox
