// spawn_confined(): clone into fresh namespaces, assemble the view, pivot, confine, execve.
#include <fcntl.h>
#include <linux/audit.h>
#include <linux/capability.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/mount.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/statfs.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_set>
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

// socket(2) and io_uring_setup(2) fail with EACCES; clone(2) and unshare(2) asking
// for a new user namespace (where the agent would hold capabilities again) fail with
// EPERM; clone3(2), whose flags a filter cannot read, fails with ENOSYS, so the C
// library falls back to clone(2). A system call of another architecture (i386's
// socketcall through int 0x80, x32) kills the process.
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
    auto error = [](int number) { return SECCOMP_RET_ERRNO | (number & SECCOMP_RET_DATA); };
    statement(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch));
    jump(BPF_JMP | BPF_JEQ | BPF_K, kAuditArch, 1, 0);
    statement(BPF_RET | BPF_K, SECCOMP_RET_KILL_PROCESS);
    statement(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr));
    if (kHasX32) {
      jump(BPF_JMP | BPF_JGE | BPF_K, 0x40000000u, 0, 1);
      statement(BPF_RET | BPF_K, SECCOMP_RET_KILL_PROCESS);
    }
    // Offsets count the instructions skipped (the layout is written out below).
    jump(BPF_JMP | BPF_JEQ | BPF_K, SYS_socket, 9, 0);          // -> EACCES
    jump(BPF_JMP | BPF_JEQ | BPF_K, SYS_io_uring_setup, 8, 0);  // -> EACCES
    jump(BPF_JMP | BPF_JEQ | BPF_K, SYS_clone3, 8, 0);          // -> ENOSYS
    jump(BPF_JMP | BPF_JEQ | BPF_K, SYS_clone, 2, 0);           // -> flags
    jump(BPF_JMP | BPF_JEQ | BPF_K, SYS_unshare, 1, 0);         // -> flags
    statement(BPF_RET | BPF_K, SECCOMP_RET_ALLOW);
    // flags: the low word of the first argument (little-endian on both architectures).
    statement(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, args[0]));
    jump(BPF_JMP | BPF_JSET | BPF_K, CLONE_NEWUSER, 0, 1);
    statement(BPF_RET | BPF_K, error(EPERM));
    statement(BPF_RET | BPF_K, SECCOMP_RET_ALLOW);
    statement(BPF_RET | BPF_K, error(EACCES));
    statement(BPF_RET | BPF_K, error(ENOSYS));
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

// mount_setattr(2) (Linux 5.12), spelled out: <linux/mount.h> clashes with <sys/mount.h>.
struct MountAttr {
  std::uint64_t attr_set, attr_clr, propagation, userns_fd;
};
constexpr std::uint64_t kMountReadOnly = 0x1, kMountNoSuid = 0x2, kMountNoDev = 0x4;
constexpr long kAtRecursive = 0x8000;

// What the child reports through the error pipe when a step fails.
struct ChildFailure {
  int step;
  int error;
  int entry;  // the view entry being assembled, or -1
};
enum Step : int {
  kStepSync = 1,
  kStepPrivate,
  kStepRoot,
  kStepEntry,
  kStepProc,
  kStepWork,
  kStepSeal,
  kStepPivot,
  kStepLandlock,
  kStepCapabilities,
  kStepCredentials,
  kStepProcessGroup,
  kStepLimits,
  kStepDirectory,
  kStepDescriptors,
  kStepNoNewPrivs,
  kStepRestrict,
  kStepSeccomp,
  kStepRelease,
  kStepExec,
};
const char* step_name(int step) {
  switch (step) {
    case kStepSync:
      return "waiting for the user namespace maps";
    case kStepPrivate:
      return "making the mount namespace private";
    case kStepRoot:
      return "mounting the view's tmpfs root";
    case kStepEntry:
      return "assembling the view";
    case kStepProc:
      return "mounting /proc";
    case kStepWork:
      return "mounting the work tmpfs";
    case kStepSeal:
      return "remounting the view read-only";
    case kStepPivot:
      return "pivot_root into the view";
    case kStepLandlock:
      return "creating the Landlock ruleset";
    case kStepCapabilities:
      return "dropping capabilities";
    case kStepCredentials:
      return "switching to the unprivileged user";
    case kStepProcessGroup:
      return "setpgid";
    case kStepLimits:
      return "setrlimit";
    case kStepDirectory:
      return "chdir to the work directory";
    case kStepDescriptors:
      return "setting up stdin, stdout and stderr";
    case kStepNoNewPrivs:
      return "PR_SET_NO_NEW_PRIVS";
    case kStepRestrict:
      return "landlock_restrict_self";
    case kStepSeccomp:
      return "installing the seccomp filter";
    case kStepRelease:
      return "waiting to be released";
    default:
      return "execve";
  }
}

// Directories the reaper makes (mode 0755, in order) before a step: the parents of
// its target that no earlier step made, listed by the caller, which knows them all.
// (Making every parent of every target would cost the reaper a system call per path
// component and entry, most of them failing with EEXIST.) Errors show at the step.
struct Directories {
  const char* const* paths;
  int count;
};

// One view entry as the reaper assembles it: paths below the staging directory.
struct MountStep {
  Directories parents;
  ViewEntry::Kind kind;
  const char* target;  // staging + path
  const char* source;  // kBind, kDevice: host path; kSymlink: link text; kOver: staging + path
  bool directory;
  const char* bytes;  // kFile
  std::size_t size;
  unsigned mode;
};

// Everything the children need, prepared by the parent before clone (they allocate
// nothing). It lives in the parent's frame until the agent has called execve.
struct ChildPlan {
  const char* executable;
  const char* exec_file;  // or null
  char* const* argv;
  char* const* envp;
  const char* staging;
  const char* root_options;  // the view's tmpfs
  const MountStep* steps;
  int step_count;
  const char* proc_target;  // staging + "/proc"
  const char* work_target;  // staging + work
  Directories work_parents;
  const char* work_options;
  const char* work;  // as the agent sees it
  int stdin_fd, stdout_fd, stderr_fd;
  int sync_read, sync_write, error_write, status_write;
  internal::LandlockPlan landlock;
  bool as_nobody;
  bool die_with_parent;
  rlimit address_space, processes, file_size, core;
  const sock_fprog* filter;
};

[[noreturn]] PROOFLINE_CHILD_CODE void child_fail(const ChildPlan& plan, int step, long result,
                                                  int entry = -1) {
  const ChildFailure failure{step, static_cast<int>(-result), entry};
  raw_syscall(SYS_write, plan.error_write, reinterpret_cast<long>(&failure), sizeof failure);
  for (;;) raw_syscall(SYS_exit_group, 127);
}

// dup2 (which aarch64 lacks as a system call): onto itself, it only clears CLOEXEC.
PROOFLINE_CHILD_CODE long move_descriptor(int from, int to) {
  if (from == to) return raw_syscall(SYS_fcntl, to, F_SETFD, 0);
  return raw_syscall(SYS_dup3, from, to, 0);
}

// The reaper's umask is 0 while it assembles the view, so these are the modes given.
PROOFLINE_CHILD_CODE void make_directories(const Directories& directories) {
  for (int i = 0; i < directories.count; ++i)
    raw_syscall(SYS_mkdirat, AT_FDCWD, reinterpret_cast<long>(directories.paths[i]), 0755);
}

PROOFLINE_CHILD_CODE long make_mount_point(const char* target, bool directory) {
  if (directory) {
    const long r = raw_syscall(SYS_mkdirat, AT_FDCWD, reinterpret_cast<long>(target), 0755);
    return r == -EEXIST ? 0 : r;
  }
  const long fd = raw_syscall(SYS_openat, AT_FDCWD, reinterpret_cast<long>(target),
                              O_CREAT | O_RDONLY | O_CLOEXEC | O_NOFOLLOW, 0444);
  if (fd >= 0) raw_syscall(SYS_close, fd);
  return 0;  // an existing file (a bound one, say) is a mount point too
}

PROOFLINE_CHILD_CODE long bind_read_only(const char* source, const char* target, bool recursive,
                                         std::uint64_t attributes) {
  long r = raw_syscall(SYS_mount, reinterpret_cast<long>(source), reinterpret_cast<long>(target), 0,
                       MS_BIND | (recursive ? MS_REC : 0), 0);
  if (r != 0) return r;
  MountAttr attr{attributes, 0, 0, 0};
  return raw_syscall(SYS_mount_setattr, AT_FDCWD, reinterpret_cast<long>(target),
                     recursive ? kAtRecursive : 0, reinterpret_cast<long>(&attr), sizeof attr);
}

PROOFLINE_CHILD_CODE long write_file(const MountStep& step) {
  const long fd = raw_syscall(SYS_openat, AT_FDCWD, reinterpret_cast<long>(step.target),
                              O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC | O_NOFOLLOW, step.mode);
  if (fd < 0) return fd;
  std::size_t done = 0;
  long r = 0;
  while (done < step.size) {
    r = raw_syscall(SYS_write, fd, reinterpret_cast<long>(step.bytes + done), step.size - done);
    if (r == -EINTR) continue;
    if (r <= 0) break;
    done += static_cast<std::size_t>(r);
  }
  raw_syscall(SYS_close, fd);
  if (done == step.size) return 0;
  return r < 0 ? r : -EIO;
}

PROOFLINE_CHILD_CODE long assemble(const MountStep& step) {
  const std::uint64_t sealed = kMountReadOnly | kMountNoSuid | kMountNoDev;
  long r = 0;
  make_directories(step.parents);
  switch (step.kind) {
    case ViewEntry::Kind::kBind:
      if ((r = make_mount_point(step.target, step.directory)) != 0) return r;
      r = bind_read_only(step.source, step.target, step.directory, sealed);
      return r == -ENOENT ? 0 : r;  // gone since the view was computed: not shown
    case ViewEntry::Kind::kDevice:
      if ((r = make_mount_point(step.target, false)) != 0) return r;
      // Read-only mount: the device still reads and writes, but utime and chmod fail.
      return bind_read_only(step.source, step.target, false, kMountReadOnly | kMountNoSuid);
    case ViewEntry::Kind::kSymlink:
      r = raw_syscall(SYS_symlinkat, reinterpret_cast<long>(step.source), AT_FDCWD,
                      reinterpret_cast<long>(step.target));
      return r == -EEXIST ? 0 : r;
    case ViewEntry::Kind::kFile:
      return write_file(step);
    case ViewEntry::Kind::kOver:
      if ((r = make_mount_point(step.target, false)) != 0) return r;
      return bind_read_only(step.source, step.target, false, sealed);
  }
  return -EINVAL;
}

// The agent: a CLONE_VM|CLONE_VFORK child of the reaper (the reaper is suspended, its
// stack and ours untouched) that confines itself and calls execve. Everything here
// changes this task only (credentials, Landlock domain, seccomp filter, limits,
// descriptor table and cwd are per task), so the reaper stays outside the agent's
// Landlock domain: the agent can neither ptrace it (its memory is ours) nor signal it.
// `ruleset` is passed through the reaper's descriptor table (copied at clone).
// What the reaper hands the agent: the plan and the ruleset it made (no copy of the
// plan, which could call memcpy, an instrumented function under a sanitizer).
struct AgentStart {
  const ChildPlan* plan;
  int ruleset;
  long umask;
};

PROOFLINE_CHILD_CODE int agent_main(void* argument) {
  const AgentStart& start = *static_cast<const AgentStart*>(argument);
  const ChildPlan& plan = *start.plan;
  long r = 0;
  // Nothing in the bounding set: no execve can give a capability back.
  for (int cap = 0; cap <= 63; ++cap) {
    r = raw_syscall(SYS_prctl, PR_CAPBSET_DROP, cap);
    if (r == -EINVAL) break;  // past the last capability this kernel knows
    if (r != 0) child_fail(plan, kStepCapabilities, r);
  }
  if ((r = raw_syscall(SYS_prctl, PR_CAP_AMBIENT, PR_CAP_AMBIENT_CLEAR_ALL, 0, 0, 0)) != 0)
    child_fail(plan, kStepCapabilities, r);
  if (plan.as_nobody) {
    // From uid 0 to 65534 without PR_SET_KEEPCAPS: the kernel clears every set.
    if ((r = raw_syscall(SYS_setgroups, 0, 0)) != 0 ||
        (r = raw_syscall(SYS_setresgid, kNobody, kNobody, kNobody)) != 0 ||
        (r = raw_syscall(SYS_setresuid, kNobody, kNobody, kNobody)) != 0)
      child_fail(plan, kStepCredentials, r);
  }
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct none[2]{};
  if ((r = raw_syscall(SYS_capset, reinterpret_cast<long>(&header),
                       reinterpret_cast<long>(none))) != 0)
    child_fail(plan, kStepCapabilities, r);
  raw_syscall(SYS_umask, start.umask);
  // Signal dispositions and mask are the reaper's (all default, none blocked).
  if ((r = raw_syscall(SYS_prlimit64, 0, RLIMIT_AS, reinterpret_cast<long>(&plan.address_space),
                       0)) != 0 ||
      (r = raw_syscall(SYS_prlimit64, 0, RLIMIT_NPROC, reinterpret_cast<long>(&plan.processes),
                       0)) != 0 ||
      (r = raw_syscall(SYS_prlimit64, 0, RLIMIT_FSIZE, reinterpret_cast<long>(&plan.file_size),
                       0)) != 0 ||
      (r = raw_syscall(SYS_prlimit64, 0, RLIMIT_CORE, reinterpret_cast<long>(&plan.core), 0)) != 0)
    child_fail(plan, kStepLimits, r);
  if ((r = raw_syscall(SYS_chdir, reinterpret_cast<long>(plan.work))) != 0)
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
  if ((r = raw_syscall(SYS_landlock_restrict_self, start.ruleset, 0)) != 0)
    child_fail(plan, kStepRestrict, r);
  if ((r = raw_syscall(SYS_prctl, PR_SET_SECCOMP, SECCOMP_MODE_FILTER,
                       reinterpret_cast<long>(plan.filter))) != 0)
    child_fail(plan, kStepSeccomp, r);
  // The sealed copy itself, whatever becomes of any path meanwhile.
  long exec_fd = -1;
  if (plan.exec_file != nullptr) {
    exec_fd = raw_syscall(SYS_openat, AT_FDCWD, reinterpret_cast<long>(plan.exec_file),
                          O_RDONLY | O_CLOEXEC, 0);
    if (exec_fd < 0) child_fail(plan, kStepExec, exec_fd);
  }
  // Confined and ready: the agent starts when the caller says so (ConfinedChild), and
  // then only execve is left to do.
  char go = 0;
  r = raw_syscall(SYS_read, plan.sync_read, reinterpret_cast<long>(&go), 1);
  if (r != 1) child_fail(plan, kStepRelease, r < 0 ? r : -EPIPE);
  if (exec_fd >= 0) {
    r = raw_syscall(SYS_execveat, exec_fd, reinterpret_cast<long>(""),
                    reinterpret_cast<long>(plan.argv), reinterpret_cast<long>(plan.envp),
                    AT_EMPTY_PATH);
  } else {
    r = raw_syscall(SYS_execve, reinterpret_cast<long>(plan.executable),
                    reinterpret_cast<long>(plan.argv), reinterpret_cast<long>(plan.envp));
  }
  child_fail(plan, kStepExec, r);
}

// Stack of the agent child, on the reaper's stack (the reaper waits while it runs).
constexpr std::size_t kAgentStackBytes = 32 * 1024;

// One Landlock rule beneath `path` of the view (after pivot_root).
PROOFLINE_CHILD_CODE long add_rule(int ruleset, const char* path, std::uint64_t rights) {
  struct __attribute__((packed)) {
    std::uint64_t allowed_access;
    std::int32_t parent_fd;
  } attr{rights, 0};
  const long fd =
      raw_syscall(SYS_openat, AT_FDCWD, reinterpret_cast<long>(path), O_PATH | O_CLOEXEC, 0);
  if (fd < 0) return fd;
  attr.parent_fd = static_cast<std::int32_t>(fd);
  const long r = raw_syscall(SYS_landlock_add_rule, ruleset, 1 /* PATH_BENEATH */,
                             reinterpret_cast<long>(&attr), 0);
  raw_syscall(SYS_close, fd);
  return r;
}

// The reaper: PID 1 of the new namespaces, a CLONE_VM child of ours that never execs
// and touches nothing of our memory but its own stack. It assembles the view on the
// staging directory, pivots into it, starts the agent (which confines itself and
// waits for the caller's release before execve: ConfinedChild), hands back its exit
// and exits; the kernel then kills whatever is left in the namespace, and the view
// goes with the mount namespace. It stays outside the agent's Landlock domain and
// seccomp filter.
PROOFLINE_CHILD_CODE int reaper_main(void* argument) {
  const ChildPlan& plan = *static_cast<const ChildPlan*>(argument);
  if (plan.die_with_parent) raw_syscall(SYS_prctl, PR_SET_PDEATHSIG, SIGKILL);
  raw_syscall(SYS_close, plan.sync_write);
  // The agent's process group is this process's (the caller signals the group).
  long r = raw_syscall(SYS_setpgid, 0, 0);
  if (r != 0) child_fail(plan, kStepProcessGroup, r);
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
  // The view's files and directories get exactly their modes; the agent gets the
  // caller's umask back.
  const long umask = raw_syscall(SYS_umask, 0);

  // The view: nothing of ours propagates to the host, a tmpfs root on the staging
  // directory, the entries, /proc (while the host's is still visible: the kernel
  // mounts a procfs only where one is fully visible already), work/, then the root
  // sealed read-only and made "/".
  if ((r = raw_syscall(SYS_mount, 0, reinterpret_cast<long>("/"), 0, MS_REC | MS_PRIVATE, 0)) != 0)
    child_fail(plan, kStepPrivate, r);
  if ((r = raw_syscall(SYS_mount, reinterpret_cast<long>("tmpfs"),
                       reinterpret_cast<long>(plan.staging), reinterpret_cast<long>("tmpfs"),
                       MS_NOSUID | MS_NODEV, reinterpret_cast<long>(plan.root_options))) != 0)
    child_fail(plan, kStepRoot, r);
  // Everything above needs no user or group map; creating files does. Doing it first
  // lets the caller write the maps meanwhile, so that this read seldom has to wait.
  char byte = 0;
  r = raw_syscall(SYS_read, plan.sync_read, reinterpret_cast<long>(&byte), 1);
  if (r != 1) child_fail(plan, kStepSync, r < 0 ? r : -EPIPE);
  for (int i = 0; i < plan.step_count; ++i)
    if ((r = assemble(plan.steps[i])) != 0) child_fail(plan, kStepEntry, r, i);
  if ((r = make_mount_point(plan.proc_target, true)) != 0 ||
      (r = raw_syscall(SYS_mount, reinterpret_cast<long>("proc"),
                       reinterpret_cast<long>(plan.proc_target), reinterpret_cast<long>("proc"),
                       MS_NOSUID | MS_NODEV | MS_NOEXEC, 0)) != 0)
    child_fail(plan, kStepProc, r);
  make_directories(plan.work_parents);
  if ((r = make_mount_point(plan.work_target, true)) != 0 ||
      (r = raw_syscall(SYS_mount, reinterpret_cast<long>("tmpfs"),
                       reinterpret_cast<long>(plan.work_target), reinterpret_cast<long>("tmpfs"),
                       MS_NOSUID | MS_NODEV, reinterpret_cast<long>(plan.work_options))) != 0)
    child_fail(plan, kStepWork, r);
  MountAttr read_only{kMountReadOnly | kMountNoSuid | kMountNoDev, 0, 0, 0};
  if ((r = raw_syscall(SYS_mount_setattr, AT_FDCWD, reinterpret_cast<long>(plan.staging), 0,
                       reinterpret_cast<long>(&read_only), sizeof read_only)) != 0)
    child_fail(plan, kStepSeal, r);
  if ((r = raw_syscall(SYS_chdir, reinterpret_cast<long>(plan.staging))) != 0 ||
      (r = raw_syscall(SYS_pivot_root, reinterpret_cast<long>("."), reinterpret_cast<long>("."))) !=
          0 ||
      (r = raw_syscall(SYS_umount2, reinterpret_cast<long>("."), MNT_DETACH)) != 0 ||
      (r = raw_syscall(SYS_chdir, reinterpret_cast<long>("/"))) != 0)
    child_fail(plan, kStepPivot, r);

  // The Landlock ruleset, on the view's own mounts; the agent restricts itself with it.
  const long ruleset =
      raw_syscall(SYS_landlock_create_ruleset, reinterpret_cast<long>(&plan.landlock.attr),
                  static_cast<long>(plan.landlock.size), 0);
  if (ruleset < 0) child_fail(plan, kStepLandlock, ruleset);
  if ((r = add_rule(static_cast<int>(ruleset), "/", plan.landlock.read)) != 0 ||
      (r = add_rule(static_cast<int>(ruleset), plan.work, plan.landlock.read_write)) != 0 ||
      (r = add_rule(static_cast<int>(ruleset), "/dev/null", plan.landlock.device_write)) != 0 ||
      (r = add_rule(static_cast<int>(ruleset), "/dev/full", plan.landlock.device_write)) != 0)
    child_fail(plan, kStepLandlock, r);
  AgentStart agent_start;
  agent_start.plan = &plan;
  agent_start.ruleset = static_cast<int>(ruleset);
  agent_start.umask = umask;

  // What the reaper needs once the agent has exec'd (the plan is gone by then).
  const int status_write = plan.status_write;
  const char* const work = plan.work;
  alignas(16) char agent_stack[kAgentStackBytes];
  const long agent = ::clone(agent_main, agent_stack + sizeof agent_stack,
                             CLONE_VM | CLONE_VFORK | SIGCHLD, &agent_start);
  if (agent < 0) child_fail(plan, kStepExec, -EAGAIN);
  // `work` lives in the caller's plan: copy it before the caller may free it (the
  // agent has exec'd or failed now; the caller frees the plan at end of file on the
  // error pipe, which needs this process to close it below).
  char work_path[4096];
  std::size_t n = 0;
  for (; work[n] != 0 && n + 1 < sizeof work_path; ++n) work_path[n] = work[n];
  work_path[n] = 0;
  // Keep only the status pipe.
  if (status_write > 0) raw_syscall(SYS_close_range, 0, status_write - 1, 0);
  raw_syscall(SYS_close_range, status_write + 1, ~0u, 0);
  for (;;) {
    int status = 0;
    const long got = raw_syscall(SYS_wait4, -1, reinterpret_cast<long>(&status), 0, 0);
    if (got == -EINTR) continue;
    if (got == agent || got < 0) {
      // Whatever the agent left in the namespace is killed and reaped before its exit
      // is handed over: from then on nothing of the job runs, and the caller need not
      // wait for this process's own exit (the namespaces' teardown) to go on.
      if (got == agent) {
        raw_syscall(SYS_kill, -1, SIGKILL);
        for (;;) {
          int ignored = 0;
          const long left = raw_syscall(SYS_wait4, -1, reinterpret_cast<long>(&ignored), 0, 0);
          if (left == -EINTR) continue;
          if (left < 0) break;  // ECHILD: no process is left
        }
      }
      struct statfs space;  // filled by the call (no initialiser: no memset here)
      const bool full = raw_syscall(SYS_statfs, reinterpret_cast<long>(work_path),
                                    reinterpret_cast<long>(&space)) == 0 &&
                        space.f_bavail == 0;
      AgentExit exit;
      exit.wait_status = status;
      exit.disk_full = full;
      raw_syscall(SYS_write, status_write, reinterpret_cast<long>(&exit), sizeof exit);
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

// The reaper's steps for a policy: every path below the staging directory.
struct PreparedView {
  std::vector<std::string> strings;          // targets and kOver sources (stable: reserved)
  std::deque<std::string> directories;       // made by the reaper, in order
  std::vector<const char*> directory_paths;  // pointers into `directories`
  std::vector<MountStep> steps;
  std::vector<const ViewEntry*> entries;  // for messages
  std::string root_options, work_options, proc_target, work_target;
  Directories work_parents{nullptr, 0};

  PreparedView(const Policy& policy, unsigned agent_uid) {
    std::size_t count = policy.entries.size() + (policy.fixed ? policy.fixed->size() : 0);
    strings.reserve(2 * count);
    std::uint64_t file_bytes = 0;
    // Paths below the staging directory that exist once the steps so far have run
    // (those a step found in a bound directory, or failed to make, are listed again:
    // the reaper's mkdirat then fails as it would have, harmlessly).
    std::unordered_set<std::string> made;
    std::vector<std::pair<std::size_t, std::size_t>> ranges;  // into directory_paths
    auto parents_of = [&](const std::string& target) {
      const std::size_t first = directories.size();
      for (std::size_t slash = target.find('/', policy.staging.size() + 1);
           slash != std::string::npos; slash = target.find('/', slash + 1)) {
        std::string parent = target.substr(0, slash);
        if (made.insert(parent).second) directories.push_back(std::move(parent));
      }
      made.insert(target);
      ranges.emplace_back(first, directories.size() - first);
    };
    auto add = [&](const ViewEntry& entry) {
      strings.push_back(policy.staging + entry.path);
      parents_of(strings.back());
      MountStep step{{nullptr, 0},
                     entry.kind,
                     strings.back().c_str(),
                     entry.source.c_str(),
                     entry.directory,
                     nullptr,
                     0,
                     entry.mode};
      if (entry.kind == ViewEntry::Kind::kOver) {
        strings.push_back(policy.staging + entry.source);
        step.source = strings.back().c_str();
      }
      if (entry.kind == ViewEntry::Kind::kFile && entry.bytes != nullptr) {
        step.bytes = entry.bytes->data();
        step.size = entry.bytes->size();
        file_bytes += step.size;
      }
      steps.push_back(step);
      entries.push_back(&entry);
    };
    if (policy.fixed != nullptr)
      for (const ViewEntry& entry : *policy.fixed) add(entry);
    for (const ViewEntry& entry : policy.entries) add(entry);
    // The root holds the files written into it plus directories, links and mount
    // points; it is read-only before the agent starts.
    root_options = "mode=0755,size=" + std::to_string(file_bytes + (4u << 20));
    const std::uint64_t disk =
        policy.limits.disk_bytes == 0 ? Limits::kDefaultDiskBytes : policy.limits.disk_bytes;
    work_options = "mode=0700,size=" + std::to_string(disk) + ",uid=" + std::to_string(agent_uid) +
                   ",gid=" + std::to_string(agent_uid == kNobody ? kNobody : ::getgid());
    proc_target = policy.staging + "/proc";
    work_target = policy.staging + policy.work;
    made.insert(proc_target);  // the reaper makes it, right below the root
    parents_of(work_target);
    for (const std::string& directory : directories) directory_paths.push_back(directory.c_str());
    auto range = [&](std::size_t i) {
      return Directories{directory_paths.data() + ranges[i].first,
                         static_cast<int>(ranges[i].second)};
    };
    for (std::size_t i = 0; i < steps.size(); ++i) steps[i].parents = range(i);
    work_parents = range(steps.size());
  }
};

}  // namespace

// What a ConfinedChild keeps until its reaper no longer reads it: the plan, and what
// the plan points to (the view's paths, argv, envp).
struct ConfinedChild::State {
  std::string executable, exec_file, work;
  std::vector<std::string> argv_strings, environment;
  std::vector<char*> argv, envp;
  std::unique_ptr<PreparedView> view;
  ChildPlan plan{};
  pid_t pid = -1;
  int pid_fd = -1;  // names the reaper whoever reaps it (no pid reuse)
  int sync_write = -1, error_read = -1, status_read = -1;
  bool released = false;
  bool settled = false;  // the setup's outcome is known: the reaper reads nothing of ours

  ~State() {
    for (int fd : {pid_fd, sync_write, error_read, status_read})
      if (fd >= 0) ::close(fd);
  }
  // The message spawn_confined() gives for a failure the reaper or the agent reported.
  std::string message(const ChildFailure& failure) const {
    if (failure.step == kStepExec)
      return "cannot execute " + executable + " in " + work + ": " + std::strerror(failure.error);
    std::string text = std::string("cannot confine ") + executable + ": " + step_name(failure.step);
    if (failure.entry >= 0 && failure.entry < static_cast<int>(view->entries.size())) {
      const ViewEntry& entry = *view->entries[failure.entry];
      text += " (" + entry.path + (entry.source.empty() ? "" : " from " + entry.source) + ")";
    }
    return text + ": " + std::strerror(failure.error);
  }
};

ConfinedChild::ConfinedChild(std::unique_ptr<State> state) : state_(std::move(state)) {}

ConfinedChild::~ConfinedChild() {
  if (state_->settled || state_->pid_fd < 0) return;
  // The reaper may still read the plan: end it, and wait for its exit (not reaping it:
  // its pid is the owner's) before the plan goes.
  ::syscall(SYS_pidfd_send_signal, state_->pid_fd, SIGKILL, nullptr, 0);
  struct pollfd exited {
    state_->pid_fd, POLLIN, 0
  };
  while (::poll(&exited, 1, -1) < 0 && errno == EINTR) {
  }
}

pid_t ConfinedChild::pid() const { return state_->pid; }

int ConfinedChild::take_status_fd() {
  const int fd = state_->status_read;
  state_->status_read = -1;
  return fd;
}

int ConfinedChild::setup_fd() const { return state_->settled ? -1 : state_->error_read; }

bool ConfinedChild::release(std::string* error) {
  if (state_->released) return true;
  state_->released = true;
  const char go = 1;
  const bool sent = ::send(state_->sync_write, &go, 1, MSG_NOSIGNAL) == 1;
  ::close(state_->sync_write);  // without the byte, the reaper exits
  state_->sync_write = -1;
  if (!sent) *error = std::string("cannot release the confined child: ") + std::strerror(errno);
  return sent;
}

ConfinedChild::Setup ConfinedChild::setup(std::string* error) {
  if (state_->settled) return Setup::kStarted;
  ChildFailure failure{};
  const ssize_t got = ::read(state_->error_read, &failure, sizeof failure);
  if (got < 0 && (errno == EAGAIN || errno == EINTR)) return Setup::kPending;
  // End of file: the agent has called execve and the reaper dropped its copy (or the
  // reaper was killed). Either way nothing reads the plan any more.
  state_->settled = true;
  ::close(state_->error_read);
  state_->error_read = -1;
  if (got == 0) return Setup::kStarted;
  *error = got == static_cast<ssize_t>(sizeof failure) ? state_->message(failure)
                                                       : "the confined child died during setup";
  return Setup::kFailed;
}

std::unique_ptr<ConfinedChild> ConfinedChild::prepare(const SpawnRequest& request,
                                                      std::string* error) {
  const Support& support = probe();
  if (!support.usable()) {
    *error = support.problem;
    return nullptr;
  }
  static const SyscallFilter filter;
  const Policy& policy = *request.policy;

  const uid_t uid = ::getuid();
  const gid_t gid = ::getgid();
  const bool as_nobody = ::geteuid() == 0;
  // A root caller maps its own 0 (the reaper, which assembles the view) and 65534,
  // the user the agent becomes; anyone else maps just itself.
  const std::string uid_map = as_nobody ? "0 0 1\n65534 65534 1\n"
                                        : std::to_string(uid) + " " + std::to_string(uid) + " 1\n";
  const std::string gid_map = as_nobody ? "0 0 1\n65534 65534 1\n"
                                        : std::to_string(gid) + " " + std::to_string(gid) + " 1\n";
  auto state = std::make_unique<State>();
  state->executable = request.executable;
  state->exec_file = request.exec_file;
  state->work = policy.work;
  state->argv_strings = request.argv;
  state->environment = request.environment;
  state->argv = pointers(state->argv_strings);
  state->envp = pointers(state->environment);
  state->view = std::make_unique<PreparedView>(policy, as_nobody ? kNobody : uid);
  const PreparedView& view = *state->view;

  int sync_pipe[2] = {-1, -1};
  int error_pipe[2] = {-1, -1};
  int status_pipe[2] = {-1, -1};
  auto close_all = [&]() {
    for (int fd :
         {sync_pipe[0], sync_pipe[1], error_pipe[0], error_pipe[1], status_pipe[0], status_pipe[1]})
      if (fd >= 0) ::close(fd);
  };
  // The reaper's go-ahead (after the maps, then at release) goes through a socket, so
  // that sending it to a reaper already gone is an error, not our SIGPIPE.
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sync_pipe) != 0 ||
      ::pipe2(error_pipe, O_CLOEXEC | O_NONBLOCK) != 0 ||
      ::pipe2(status_pipe, O_CLOEXEC | O_NONBLOCK) != 0) {
    *error = std::string("cannot create pipes: ") + std::strerror(errno);
    close_all();
    return nullptr;
  }
  ReaperStacks::Stack* stack = reaper_stacks().take();
  if (stack == nullptr) {
    *error = std::string("cannot map the reaper's stack: ") + std::strerror(errno);
    close_all();
    return nullptr;
  }
  const Limits& limits = policy.limits;
  state->plan = ChildPlan{state->executable.c_str(),
                          state->exec_file.empty() ? nullptr : state->exec_file.c_str(),
                          state->argv.data(),
                          state->envp.data(),
                          policy.staging.c_str(),
                          view.root_options.c_str(),
                          view.steps.data(),
                          static_cast<int>(view.steps.size()),
                          view.proc_target.c_str(),
                          view.work_target.c_str(),
                          view.work_parents,
                          view.work_options.c_str(),
                          policy.work.c_str(),
                          request.stdin_fd,
                          request.stdout_fd,
                          request.stderr_fd,
                          sync_pipe[0],
                          sync_pipe[1],
                          error_pipe[1],
                          status_pipe[1],
                          internal::landlock_plan(support.landlock_abi),
                          as_nobody,
                          policy.die_with_parent,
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
                          CLONE_VM | CLONE_NEWUSER | CLONE_NEWPID | CLONE_NEWNS | CLONE_NEWIPC |
                              CLONE_NEWUTS | CLONE_CHILD_CLEARTID | SIGCHLD,
                          &state->plan, nullptr, nullptr, &stack->tid);
  const int clone_errno = errno;
  ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  ::close(sync_pipe[0]);
  ::close(error_pipe[1]);
  ::close(status_pipe[1]);
  if (pid < 0) {
    reaper_stacks().give_back(stack);
    ::close(sync_pipe[1]);
    ::close(error_pipe[0]);
    ::close(status_pipe[0]);
    *error = std::string("clone: ") + std::strerror(clone_errno);
    return nullptr;
  }
  state->pid = static_cast<pid_t>(pid);
  state->pid_fd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  if (state->pid_fd < 0) {
    // Without it the reaper could not be waited for safely (kernels before 5.3, which
    // have no Landlock ABI 3 either).
    *error = std::string("pidfd_open: ") + std::strerror(errno);
    ::kill(pid, SIGKILL);
    ::close(sync_pipe[1]);
    ::close(error_pipe[0]);
    ::close(status_pipe[0]);
    reap(state->pid);
    state->settled = true;
    return nullptr;
  }
  state->sync_write = sync_pipe[1];
  state->error_read = error_pipe[0];
  state->status_read = status_pipe[0];
  const pid_t child = state->pid;
  bool mapped = (as_nobody || write_proc_file(child, "setgroups", "deny", error)) &&
                write_proc_file(child, "uid_map", uid_map, error) &&
                write_proc_file(child, "gid_map", gid_map, error);
  if (mapped) {
    const char go = 1;
    mapped = ::send(state->sync_write, &go, 1, MSG_NOSIGNAL) == 1;
    if (!mapped) *error = "cannot release the child";
  }
  if (!mapped) {
    // Without the byte the reaper exits; once it has, nothing reads the plan.
    ::close(state->sync_write);
    state->sync_write = -1;
    reap(child);
    state->settled = true;
    return nullptr;
  }
  return std::unique_ptr<ConfinedChild>(new ConfinedChild(std::move(state)));
}

pid_t spawn_confined(const SpawnRequest& request, int* status_fd, std::string* error) {
  std::unique_ptr<ConfinedChild> child = ConfinedChild::prepare(request, error);
  if (child == nullptr) return -1;
  ConfinedChild::Setup setup = ConfinedChild::Setup::kPending;
  if (child->release(error)) {
    for (;;) {
      setup = child->setup(error);
      if (setup != ConfinedChild::Setup::kPending) break;
      struct pollfd news {
        child->setup_fd(), POLLIN, 0
      };
      ::poll(&news, 1, -1);
    }
  } else {
    std::string ignored;
    while ((setup = child->setup(&ignored)) == ConfinedChild::Setup::kPending) {
      struct pollfd news {
        child->setup_fd(), POLLIN, 0
      };
      ::poll(&news, 1, -1);
    }
    setup = ConfinedChild::Setup::kFailed;
  }
  const pid_t pid = child->pid();
  const int status = child->take_status_fd();
  if (setup == ConfinedChild::Setup::kFailed) {
    ::close(status);
    reap(pid);
    return -1;
  }
  *status_fd = status;
  return pid;
}

bool read_agent_status(int status_fd, AgentExit* exit) {
  AgentExit got{};
  if (::read(status_fd, &got, sizeof got) != static_cast<ssize_t>(sizeof got)) return false;
  *exit = got;
  return true;
}

}  // namespace proofline::sandbox
