// What the kernel offers (probe) and how a confinement is recorded (describe).
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "src/sandbox/landlock_rules.h"
#include "src/sandbox/sandbox.h"

namespace proofline::sandbox {
namespace {

using nlohmann::json;

json bytes_or_null(std::uint64_t value) { return value == 0 ? json(nullptr) : json(value); }

// A child in fresh user and mount namespaces that mounts a tmpfs of its own.
int probe_child(void*) {
  if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) return 1;
  return ::mount("tmpfs", "/tmp", "tmpfs", MS_NOSUID | MS_NODEV, "size=4k") == 0 ? 0 : 2;
}

Support run_probe() {
  Support support;
  support.landlock_abi = internal::landlock_abi();
  // CLONE_VM|CLONE_VFORK: no copy of this process's page tables for a child that only
  // exits (spawn.cc explains why that matters).
  alignas(16) static char stack[16 * 1024];
  const int pid = ::clone(
      probe_child, stack + sizeof stack,
      CLONE_VM | CLONE_VFORK | CLONE_NEWUSER | CLONE_NEWPID | CLONE_NEWNS | SIGCHLD, nullptr);
  const int clone_errno = errno;
  if (pid > 0) {
    int status = 0;
    while (::waitpid(static_cast<pid_t>(pid), &status, 0) < 0 && errno == EINTR) {
    }
    support.namespaces = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  if (support.landlock_abi < 3) {
    support.problem = support.landlock_abi == 0
                          ? "this kernel offers no Landlock (needs Linux >= 6.2 with "
                            "CONFIG_SECURITY_LANDLOCK and landlock in lsm=)"
                          : "this kernel's Landlock is ABI " +
                                std::to_string(support.landlock_abi) +
                                ", which does not cover truncate(2) (needs ABI >= 3, Linux >= 6.2)";
  } else if (!support.namespaces) {
    support.problem =
        std::string("this kernel refuses unprivileged user, PID and mount namespaces (") +
        (pid < 0 ? std::strerror(clone_errno) : "the probe child failed") + ")";
  } else if (::prctl(PR_GET_SECCOMP, 0, 0, 0, 0) < 0) {
    support.problem = "this kernel offers no seccomp filters (CONFIG_SECCOMP_FILTER)";
  }
  return support;
}

}  // namespace

nlohmann::json to_json(const Limits& limits) {
  return {{"address_space_bytes", bytes_or_null(limits.address_space_bytes)},
          {"max_processes", bytes_or_null(limits.max_processes)},
          {"file_size_bytes", bytes_or_null(limits.file_size_bytes)},
          {"disk_bytes", limits.disk_bytes == 0 ? Limits::kDefaultDiskBytes : limits.disk_bytes},
          {"core_bytes", 0}};
}

const Support& probe() {
  static const Support support = run_probe();
  return support;
}

nlohmann::json describe(const Support& support, const Limits& limits) {
  return {{"landlock_abi", support.landlock_abi},
          {"namespaces", {"user", "pid", "mount", "ipc", "uts"}},
          {"root", "allowlist"},
          {"uid", ::geteuid() == 0 ? "65534" : "caller"},
          {"capabilities", json::array()},
          {"seccomp", {"socket", "io_uring", "user namespaces"}},
          {"exec", "sealed copy"},
          // No cgroup is created: this bounds each process's address space, and
          // work/ (a tmpfs, so memory) by disk_bytes; not the job's total.
          {"memory", "RLIMIT_AS per process; work/ tmpfs of disk_bytes; no cgroup"},
          {"limits", to_json(limits)}};
}

}  // namespace proofline::sandbox
