// spawn_confined(): clone into fresh user and PID namespaces, set up, execve.
#include <fcntl.h>
#include <linux/audit.h>
#include <linux/capability.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "src/sandbox/landlock_rules.h"
#include "src/sandbox/sandbox.h"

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

// A system call that never touches errno: the reaper and the agent child share this
// process's memory and its thread-local storage (errno included) while this thread
// runs on, so they must not write anything of ours. Returns -errno on failure.
// Marked so that no sanitizer instruments what runs on the reaper's own stack.
#define PROOFLINE_CHILD_CODE __attribute__((no_sanitize("address", "undefined"), noinline))
PROOFLINE_CHILD_CODE long raw_syscall(long number, long a1 = 0, long a2 = 0, long a3 = 0,
                                      long a4 = 0, long a5 = 0) {
#if defined(__x86_64__)
  long result;
  register long r10 asm("r10") = a4;
  register long r8 asm("r8") = a5;
  asm volatile("syscall"
               : "=a"(result)
               : "a"(number), "D"(a1), "S"(a2), "d"(a3), "r"(r10), "r"(r8)
               : "rcx", "r11", "memory");
  return result;
#elif defined(__aarch64__)
  register long x8 asm("x8") = number;
  register long x0 asm("x0") = a1;
  register long x1 asm("x1") = a2;
  register long x2 asm("x2") = a3;
  register long x3 asm("x3") = a4;
  register long x4 asm("x4") = a5;
  asm volatile("svc 0" : "+r"(x0) : "r"(x8), "r"(x1), "r"(x2), "r"(x3), "r"(x4) : "memory", "cc");
  return x0;
#endif
}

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

// Everything the children need, prepared by the parent before clone (they allocate
// nothing). It lives in the parent's frame until the agent has called execve.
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

[[noreturn]] PROOFLINE_CHILD_CODE void child_fail(const ChildPlan& plan, int step, long result) {
  const ChildFailure failure{step, static_cast<int>(-result)};
  raw_syscall(SYS_write, plan.error_write, reinterpret_cast<long>(&failure), sizeof failure);
  for (;;) raw_syscall(SYS_exit_group, 127);
}

// dup2 (which aarch64 lacks as a system call): onto itself, it only clears CLOEXEC.
PROOFLINE_CHILD_CODE long move_descriptor(int from, int to) {
  if (from == to) return raw_syscall(SYS_fcntl, to, F_SETFD, 0);
  return raw_syscall(SYS_dup3, from, to, 0);
}

// The agent: a CLONE_VM|CLONE_VFORK child of the reaper (the reaper is suspended, its
// stack and ours untouched) that confines itself and calls execve. Everything here
// changes this task only (credentials, Landlock domain, seccomp filter, limits,
// descriptor table and cwd are per task), so the reaper stays outside the agent's
// Landlock domain: the agent can neither ptrace it (its memory is ours) nor signal it.
PROOFLINE_CHILD_CODE int agent_main(void* argument) {
  const ChildPlan& plan = *static_cast<const ChildPlan*>(argument);
  long r = 0;
  // Keep only CAP_DAC_OVERRIDE (root caller) or nothing in the bounding set.
  for (int cap = 0; cap <= 63; ++cap) {
    if (plan.as_nobody && cap == CAP_DAC_OVERRIDE) continue;
    r = raw_syscall(SYS_prctl, PR_CAPBSET_DROP, cap);
    if (r == -EINVAL) break;  // past the last capability this kernel knows
    if (r != 0) child_fail(plan, kStepCapabilities, r);
  }
  if (plan.as_nobody) {
    if ((r = raw_syscall(SYS_prctl, PR_SET_KEEPCAPS, 1)) != 0 ||
        (r = raw_syscall(SYS_setgroups, 0, 0)) != 0 ||
        (r = raw_syscall(SYS_setresgid, kNobody, kNobody, kNobody)) != 0 ||
        (r = raw_syscall(SYS_setresuid, kNobody, kNobody, kNobody)) != 0)
      child_fail(plan, kStepCredentials, r);
    __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct data[2]{};
    data[0].effective = data[0].permitted = data[0].inheritable = 1u << CAP_DAC_OVERRIDE;
    if ((r = raw_syscall(SYS_capset, reinterpret_cast<long>(&header),
                         reinterpret_cast<long>(data))) != 0 ||
        (r = raw_syscall(SYS_prctl, PR_CAP_AMBIENT, PR_CAP_AMBIENT_RAISE, CAP_DAC_OVERRIDE)) != 0)
      child_fail(plan, kStepCredentials, r);
  }
  // Signal dispositions and mask are the reaper's (all default, none blocked).
  if ((r = raw_syscall(SYS_prlimit64, 0, RLIMIT_AS, reinterpret_cast<long>(&plan.address_space),
                       0)) != 0 ||
      (r = raw_syscall(SYS_prlimit64, 0, RLIMIT_NPROC, reinterpret_cast<long>(&plan.processes),
                       0)) != 0 ||
      (r = raw_syscall(SYS_prlimit64, 0, RLIMIT_FSIZE, reinterpret_cast<long>(&plan.file_size),
                       0)) != 0 ||
      (r = raw_syscall(SYS_prlimit64, 0, RLIMIT_CORE, reinterpret_cast<long>(&plan.core), 0)) != 0)
    child_fail(plan, kStepLimits, r);
  if ((r = raw_syscall(SYS_chdir, reinterpret_cast<long>(plan.directory))) != 0)
    child_fail(plan, kStepDirectory, r);
  if ((r = move_descriptor(plan.stdin_fd, 0)) < 0 || (r = move_descriptor(plan.stdout_fd, 1)) < 0 ||
      (r = move_descriptor(plan.stderr_fd, 2)) < 0)
    child_fail(plan, kStepDescriptors, r);
  // Nothing of the parent's (a ledger opened without O_CLOEXEC, say) survives execve;
  // the error pipe and the ruleset stay open until then.
  if ((r = raw_syscall(SYS_close_range, 3, ~0u, 4 /* CLOSE_RANGE_CLOEXEC */)) != 0)
    child_fail(plan, kStepDescriptors, r);
  if ((r = raw_syscall(SYS_prctl, PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0)) != 0)
    child_fail(plan, kStepNoNewPrivs, r);
  if ((r = raw_syscall(SYS_landlock_restrict_self, plan.ruleset, 0)) != 0)
    child_fail(plan, kStepLandlock, r);
  if ((r = raw_syscall(SYS_prctl, PR_SET_SECCOMP, SECCOMP_MODE_FILTER,
                       reinterpret_cast<long>(plan.filter))) != 0)
    child_fail(plan, kStepSeccomp, r);
  r = raw_syscall(SYS_execve, reinterpret_cast<long>(plan.executable),
                  reinterpret_cast<long>(plan.argv), reinterpret_cast<long>(plan.envp));
  child_fail(plan, kStepExec, r);
}

// Stack of the agent child, on the reaper's stack (the reaper waits while it runs).
constexpr std::size_t kAgentStackBytes = 32 * 1024;

// The reaper: PID 1 of the new namespaces, a CLONE_VM child of ours that never execs
// and touches nothing of our memory but its own stack. It starts the agent, hands
// back the agent's wait status and exits, and the kernel then kills whatever is left
// in the namespace. It stays outside the agent's Landlock domain and seccomp filter.
PROOFLINE_CHILD_CODE int reaper_main(void* argument) {
  const ChildPlan& plan = *static_cast<const ChildPlan*>(argument);
  raw_syscall(SYS_close, plan.sync_write);
  char byte = 0;
  long r = raw_syscall(SYS_read, plan.sync_read, reinterpret_cast<long>(&byte), 1);
  if (r != 1) child_fail(plan, kStepSync, r < 0 ? r : -EPIPE);
  raw_syscall(SYS_close, plan.sync_read);
  // The agent's process group is this process's (the caller signals the group).
  if ((r = raw_syscall(SYS_setpgid, 0, 0)) != 0) child_fail(plan, kStepProcessGroup, r);
  // Signals at their defaults: the caller's handlers are not ours to run.
  struct kernel_sigaction {
    long handler;
    unsigned long flags;
    long restorer;
    unsigned long mask;
  } default_action{0, 0, 0, 0};
  for (int sig = 1; sig < 65; ++sig) {
    if (sig == SIGKILL || sig == SIGSTOP) continue;
    raw_syscall(SYS_rt_sigaction, sig, reinterpret_cast<long>(&default_action), 0, 8);
  }
  const unsigned long no_signals = 0;
  raw_syscall(SYS_rt_sigprocmask, SIG_SETMASK, reinterpret_cast<long>(&no_signals), 0, 8);

  // What the reaper needs once the agent has exec'd (the plan is gone by then).
  const int status_write = plan.status_write;
  alignas(16) char agent_stack[kAgentStackBytes];
  const long agent = ::clone(agent_main, agent_stack + sizeof agent_stack,
                             CLONE_VM | CLONE_VFORK | SIGCHLD, const_cast<ChildPlan*>(&plan));
  if (agent < 0) child_fail(plan, kStepExec, -EAGAIN);
  // The agent has called execve (or failed and exited): keep only the status pipe.
  if (status_write > 0) raw_syscall(SYS_close_range, 0, status_write - 1, 0);
  raw_syscall(SYS_close_range, status_write + 1, ~0u, 0);
  for (;;) {
    int status = 0;
    const long got = raw_syscall(SYS_wait4, -1, reinterpret_cast<long>(&status), 0, 0);
    if (got == -EINTR) continue;
    if (got == agent || got < 0) {
      // The agent's own wait status for the parent; then the kernel kills whatever
      // is left in the namespace as this process exits.
      raw_syscall(SYS_write, status_write, reinterpret_cast<long>(&status), sizeof status);
      for (;;) raw_syscall(SYS_exit_group, got < 0 ? 127 : 0);
    }
  }
}

// The reapers' stacks, reused once their reaper has exited: the kernel clears `tid`
// (CLONE_CHILD_CLEARTID) when the reaper is gone, whoever waits for it.
class ReaperStacks {
 public:
  static constexpr std::size_t kBytes = 128 * 1024;
  struct Stack {
    void* base;
    pid_t tid;  // set before clone, cleared by the kernel at the reaper's exit
  };

  Stack* take() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (Stack* stack : stacks_) {
      if (__atomic_load_n(&stack->tid, __ATOMIC_ACQUIRE) == 0) {
        stack->tid = -1;
        return stack;
      }
    }
    void* base = ::mmap(nullptr, kBytes, PROT_READ | PROT_WRITE,
                        MAP_PRIVATE | MAP_ANONYMOUS | MAP_STACK | MAP_NORESERVE, -1, 0);
    if (base == MAP_FAILED) return nullptr;
    ::mprotect(base, 4096, PROT_NONE);  // a guard page below
    stacks_.push_back(new Stack{base, -1});
    return stacks_.back();
  }
  // The reaper was never started (clone failed) or was reaped before it could exit.
  void give_back(Stack* stack) { __atomic_store_n(&stack->tid, 0, __ATOMIC_RELEASE); }

 private:
  std::mutex mutex_;
  std::vector<Stack*> stacks_;  // never freed: at most as many as reapers ever alive
};

ReaperStacks& reaper_stacks() {
  static ReaperStacks* stacks = new ReaperStacks;
  return *stacks;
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
  ReaperStacks::Stack* stack = nullptr;
  auto close_all = [&]() {
    for (int fd : {sync_pipe[0], sync_pipe[1], error_pipe[0], error_pipe[1], status_pipe[0],
                   status_pipe[1], ruleset})
      if (fd >= 0) ::close(fd);
  };
  if (::pipe2(sync_pipe, O_CLOEXEC) != 0 || ::pipe2(error_pipe, O_CLOEXEC) != 0 ||
      ::pipe2(status_pipe, O_CLOEXEC | O_NONBLOCK) != 0) {
    *error = std::string("cannot create pipes: ") + std::strerror(errno);
    close_all();
    return -1;
  }
  stack = reaper_stacks().take();
  if (stack == nullptr) {
    *error = std::string("cannot map the reaper's stack: ") + std::strerror(errno);
    close_all();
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

  // CLONE_VM: no copy of our page tables and no copy-on-write faults afterwards (a
  // fork of this process costs milliseconds); the reaper runs on its own stack and
  // the agent gets a fresh address space from execve. Every signal is blocked around
  // clone so that none of our handlers runs in the reaper before it resets them.
  sigset_t all, previous;
  sigfillset(&all);
  ::pthread_sigmask(SIG_SETMASK, &all, &previous);
  const int pid = ::clone(reaper_main, static_cast<char*>(stack->base) + ReaperStacks::kBytes,
                          CLONE_VM | CLONE_NEWUSER | CLONE_NEWPID | CLONE_CHILD_CLEARTID | SIGCHLD,
                          const_cast<ChildPlan*>(&plan), nullptr, nullptr, &stack->tid);
  const int clone_errno = errno;
  ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  ::close(sync_pipe[0]);
  ::close(error_pipe[1]);
  ::close(status_pipe[1]);
  if (pid < 0) {
    reaper_stacks().give_back(stack);
    ::close(ruleset);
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
  // The plan (in this frame) and argv/envp stay alive until here: end of file on the
  // error pipe means the agent has called execve and the reaper dropped its copy.
  ChildFailure failure{};
  ssize_t got;
  do {
    got = ::read(error_pipe[0], &failure, sizeof failure);
  } while (got < 0 && errno == EINTR);
  ::close(error_pipe[0]);
  ::close(ruleset);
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
