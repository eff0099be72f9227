#pragma once
// Confining one child process with what Linux gives an unprivileged process
// (agents/PROTOCOL.md "Threat model").
//
// spawn_confined() starts an executable so that, from its first instruction on:
//   - it runs as PID 2 of a fresh PID namespace inside a fresh user namespace, whose
//     PID 1 is a small reaper (the clone child, which never execs) that waits for it,
//     hands its wait status to the caller and exits: the kernel then kills every
//     process left in the namespace, setsid or not, so nothing it started outlives
//     it, and killing PID 1 (the pid the caller gets) kills them all. The agent not
//     being the namespace's init keeps signals normal (init ignores a SIGTERM, or
//     abort()'s SIGABRT, it has no handler for);
//   - the reaper is a CLONE_VM child (it shares the caller's memory, on a stack of its
//     own, and makes raw system calls only): a fork would copy the caller's page
//     tables and make every page the caller writes during the job fault, which costs
//     milliseconds per job. So the reaper stays outside the agent's Landlock domain
//     and seccomp filter: the agent (a CLONE_VFORK child of the reaper that confines
//     itself and calls execve) can neither ptrace, read through /proc nor signal it;
//   - it runs as an unprivileged user: the caller's uid when that is not 0; when
//     the caller is root, uid 65534 (so that RLIMIT_NPROC applies, which it never
//     does to uid 0) keeping only CAP_DAC_OVERRIDE, and that only over files owned
//     by root or 65534, so it can still run an agent the caller can run;
//   - Landlock (ABI >= 3) lets it read and execute everything except the protected
//     paths (Policy::protected_paths and /dev), write only below its read-write
//     paths, signal or ptrace nothing outside itself, reach no abstract unix socket
//     and mount nothing; a seccomp filter refuses socket(2) and io_uring (EACCES),
//     so it can reach neither the network nor a unix socket such as a container
//     runtime's;
//   - PR_SET_NO_NEW_PRIVS, rlimits on address space, processes, file size and core
//     dumps, every inherited descriptor above 2 closed, an allowlisted environment.
// Landlock grants access only (an allow-list), so the read grants are computed by
// readable_roots(): from "/", a directory is granted whole when no protected path
// lies beneath it, otherwise each of its entries is granted except the protected
// ones and the ancestors of protected ones, which are descended into. A file
// created later in a descended directory (a ledger's -wal, a key file) is therefore
// unreadable too.
//
// The children run raw system calls only (no errno, no glibc state: they share it
// with the caller's thread), so a multithreaded caller is fine.

#include <sys/types.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace proofline::sandbox {

/// True in a build with AddressSanitizer. Its processes (the reaper forked from this
/// one, and agents built the same way) reserve terabytes of address space, so such a
/// build sets no address-space limit by default.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

/// Resource limits of a confined process and its descendants; 0 means unlimited.
struct Limits {
  /// RLIMIT_AS, bytes of address space per process (4 GiB; unlimited under ASan).
  std::uint64_t address_space_bytes = kAddressSanitizer ? 0 : 4ull << 30;
  /// RLIMIT_NPROC, processes (and threads) of the confined user, counted inside its
  /// own user namespace, so per job.
  std::uint64_t max_processes = 256;
  /// RLIMIT_FSIZE, bytes per file written (a larger write gets SIGXFSZ).
  std::uint64_t file_size_bytes = 1ull << 30;
};

/// {"address_space_bytes": N|null, "max_processes": N|null, "file_size_bytes": N|null,
///  "core_bytes": 0}; null means unlimited.
nlohmann::json to_json(const Limits& limits);

/// What the kernel offers this process.
struct Support {
  /// The Landlock ABI version, 0 when Landlock is absent or disabled.
  int landlock_abi = 0;
  /// Unprivileged user and PID namespaces work (a probe child was started).
  bool namespaces = false;
  /// Empty when confinement is possible; otherwise one sentence saying what is missing.
  std::string problem;
  bool usable() const { return problem.empty(); }
};

/// Probes once per process (a tiny clone) and caches the answer. Landlock below
/// ABI 3 does not count: truncate(2) is not covered before it.
const Support& probe();

/// The confinement a child ran under, as recorded in verdict provenance:
/// {"landlock_abi": 7, "namespaces": ["user", "pid"], "uid": "65534" or "caller",
///  "seccomp": ["socket", "io_uring"], "limits": to_json(limits)}.
nlohmann::json describe(const Support& support, const Limits& limits);

/// The read grants for a protected set: absolute paths (canonical) to grant read and
/// execute, such that none of them is a protected path, an ancestor of one or lies
/// beneath one, and together they cover every existing path that is none of those.
/// Protected paths that do not exist are still honoured (their names are skipped
/// if they appear later only in the sense that later files are never granted).
/// Relative protected paths are made absolute against the current directory; a
/// symbolic link among them is resolved. The result is sorted.
std::vector<std::string> readable_roots(const std::vector<std::string>& protected_paths);

/// Read grants opened once (O_PATH descriptors, closed on destruction), so that many
/// rulesets can be built from them without opening each path again (about half the
/// cost of a ruleset). Paths that cannot be opened, and symbolic links, are skipped.
class OpenedGrants {
 public:
  explicit OpenedGrants(const std::vector<std::string>& paths);
  ~OpenedGrants();
  OpenedGrants(const OpenedGrants&) = delete;
  OpenedGrants& operator=(const OpenedGrants&) = delete;
  struct Grant {
    int fd;
    bool directory;
  };
  const std::vector<Grant>& grants() const { return grants_; }

 private:
  std::vector<Grant> grants_;
};

/// What a confined child may reach.
struct Policy {
  /// readable_roots() of the protected set (computed once; the set must include /dev
  /// for the device grants below to be the only devices reachable).
  std::vector<std::string> readable;
  /// When set, used instead of `readable` (the same paths, opened).
  const OpenedGrants* readable_opened = nullptr;
  /// Granted read and execute although beneath a protected path (a job's inputs).
  std::vector<std::string> read_only;
  /// Granted read, write, create and remove beneath (a job's work directory).
  std::vector<std::string> read_write;
  Limits limits;
};

/// The paths every policy protects besides the caller's: /dev (raw disks), of which
/// /dev/null, /dev/zero, /dev/full, /dev/random and /dev/urandom are granted back.
std::vector<std::string> always_protected();

struct SpawnRequest {
  std::string executable;                // not looked up on PATH
  std::vector<std::string> argv;         // argv[0] included
  std::vector<std::string> environment;  // "NAME=value", exactly this
  std::string working_directory;
  int stdin_fd = -1;  // dup2'ed onto 0, 1, 2 in the child
  int stdout_fd = -1;
  int stderr_fd = -1;
  const Policy* policy = nullptr;  // required
};

/// Starts the child confined and returns the pid of its namespace's reaper (PID 1,
/// in the caller's PID namespace), the leader of the process group the agent is in:
/// wait for that pid, signal that group. `*status_fd` receives a pipe (O_CLOEXEC,
/// O_NONBLOCK) from which read_agent_status() gives the agent's own wait status once
/// the reaper has exited; the caller closes it. Returns -1 with `error` set ("cannot
/// execute PATH: REASON", or what setup step failed) when it could not be started;
/// no child is left behind then. Blocks until the agent has called execve.
pid_t spawn_confined(const SpawnRequest& request, int* status_fd, std::string* error);

/// The agent's wait status (as waitpid() gives it), once the reaper has exited
/// normally; false when there is none (the reaper was killed: by a timeout, say).
bool read_agent_status(int status_fd, int* wait_status);

/// The environment a confined agent gets: PATH (the caller's, else a default),
/// HOME and TMPDIR set to `home`, LANG, LANGUAGE and every LC_* copied from the
/// caller; nothing else (no PROOFLINE_* variable, no credentials).
std::vector<std::string> allowlisted_environment(const std::string& home);

}  // namespace proofline::sandbox
