#pragma once
// Confining one child process with what Linux gives an unprivileged process
// (agents/PROTOCOL.md §8 "Threat model"), the way bubblewrap, nsjail and Bazel's
// linux-sandbox do, in process (no helper binary per job).
//
// spawn_confined() starts an executable so that, from its first instruction on:
//   - it sees an allowlisted file system: a fresh mount namespace whose root is a
//     small tmpfs holding only the Policy's view (View entries: the system
//     directories the loader and interpreters need, bound read-only; the agent's
//     folder and declared inputs, bound read-only minus the protected paths; files
//     written from the caller's memory, such as job.json, the model and the sealed
//     copy of the agent), /dev/{null,zero,full,random,urandom}, a /proc of its own
//     PID namespace, and one writable directory, Policy::work, a tmpfs of
//     Limits::disk_bytes. The root is remounted read-only before the agent starts, so
//     chmod, chown, setxattr and utime fail (EROFS) everywhere outside work/;
//     nothing else of the host (ledger, keys, results, sockets, /tmp, /home, /root,
//     other users' files) exists in its view;
//   - it runs as PID 2 of a fresh PID namespace inside a fresh user namespace (and
//     fresh mount, IPC and UTS namespaces), whose PID 1 is a small reaper (the clone
//     child, which never execs) that assembles the view, starts the agent and, once
//     the agent has exited, kills and reaps every process left in the namespace,
//     hands the agent's wait status (and whether work/ filled up) to the caller and
//     exits; the view, work/ included, is gone with the namespace;
//   - the reaper is a CLONE_VM child (it shares the caller's memory, on a stack of its
//     own, and makes raw system calls only): a fork would copy the caller's page
//     tables and make every page the caller writes during the job fault. The reaper
//     stays outside the agent's Landlock domain and seccomp filter: the agent (a
//     CLONE_VFORK child of the reaper that confines itself and calls execve) can
//     neither ptrace, read through /proc nor signal it;
//   - it holds no capability in any namespace: the caller's uid when that is not 0,
//     uid 65534 when the caller is root (so that RLIMIT_NPROC applies, which it never
//     does to uid 0), with empty permitted, effective, inheritable, ambient and
//     bounding sets, and a seccomp filter refuses new user namespaces (where it
//     would get capabilities back);
//   - Landlock (ABI >= 3) lets it read and execute its view, write only below
//     work/, signal or ptrace nothing outside itself, reach no abstract unix socket,
//     bind or connect no TCP port and mount nothing; the seccomp filter refuses
//     socket(2) and io_uring (EACCES), so it reaches no network; a pathname socket
//     (reachable through socketpair(2) plus sendto(2)) exists in its view only if it
//     made one in work/;
//   - PR_SET_NO_NEW_PRIVS, rlimits on address space (per process: no cgroup is
//     delegated on the hosts this was built for, see describe()), processes, file
//     size and core dumps, every inherited descriptor above 2 closed, an
//     allowlisted environment.
//
// The children run raw system calls only (no errno, no glibc state: they share it
// with the caller's thread), so a multithreaded caller is fine.

#include <sys/types.h>

#include <cstdint>
#include <memory>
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

/// Resource limits of a confined process and its descendants; 0 means unlimited
/// (except disk_bytes, which is always bounded).
struct Limits {
  /// RLIMIT_AS, bytes of address space per process (4 GiB; unlimited under ASan).
  std::uint64_t address_space_bytes = kAddressSanitizer ? 0 : 4ull << 30;
  /// RLIMIT_NPROC, processes (and threads) of the confined user, counted inside its
  /// own user namespace, so per job.
  std::uint64_t max_processes = 256;
  /// RLIMIT_FSIZE, bytes per file written (a larger write gets SIGXFSZ).
  std::uint64_t file_size_bytes = 1ull << 30;
  /// Size of the work/ tmpfs (memory-backed: it counts against the host's memory,
  /// not its disk); a write beyond it fails with ENOSPC. 0 means the default.
  std::uint64_t disk_bytes = kDefaultDiskBytes;
  static constexpr std::uint64_t kDefaultDiskBytes = 1ull << 30;
};

/// {"address_space_bytes": N|null, "max_processes": N|null, "file_size_bytes": N|null,
///  "disk_bytes": N, "core_bytes": 0}; null means unlimited.
nlohmann::json to_json(const Limits& limits);

/// What the kernel offers this process.
struct Support {
  /// The Landlock ABI version, 0 when Landlock is absent or disabled.
  int landlock_abi = 0;
  /// Unprivileged user, PID and mount namespaces work (a probe child mounted a tmpfs).
  bool namespaces = false;
  /// Empty when confinement is possible; otherwise one sentence saying what is missing.
  std::string problem;
  bool usable() const { return problem.empty(); }
};

/// Probes once per process (a tiny clone) and caches the answer. Landlock below
/// ABI 3 does not count: truncate(2) is not covered before it.
const Support& probe();

/// The confinement a child ran under, as recorded in verdict provenance:
/// {"landlock_abi": 7, "namespaces": ["user", "pid", "mount", "ipc", "uts"],
///  "root": "allowlist", "uid": "65534" or "caller", "capabilities": [],
///  "seccomp": ["socket", "io_uring", "user namespaces"], "exec": "sealed copy",
///  "memory": "RLIMIT_AS per process; no cgroup", "limits": to_json(limits)}.
nlohmann::json describe(const Support& support, const Limits& limits);

/// One step of assembling a view, in order; paths are absolute, as the agent sees
/// them (the same as on the host for what is bound). Missing parent directories are
/// made (mode 0755).
struct ViewEntry {
  enum class Kind {
    kBind,     // `source` (host) bound read-only, nosuid, nodev at `path`
    kDevice,   // a device node bound at `path` (read-only mount: no utime or chmod)
    kSymlink,  // a symbolic link at `path` pointing to `source`
    kFile,     // a file at `path` holding *bytes, with `mode`
    kOver,     // the view's `source` (a kFile) bound read-only over `path`
  };
  Kind kind = Kind::kBind;
  std::string path;
  std::string source;
  bool directory = false;  // kBind: the source is a directory
  const std::string* bytes = nullptr;
  unsigned mode = 0444;
  /// kFile: the bytes when the entry owns them (`bytes` then points here): a copy
  /// taken once per run, shared by every view that shows it.
  std::shared_ptr<const std::string> held;
};

/// The host paths beneath each of `roots` (canonicalised; symbolic links among the
/// roots' own components resolved) that a view may show, minus `protected_paths`:
/// a root with no protected path beneath it is one kBind; otherwise its entries are
/// bound one by one except the protected ones, and directories holding a protected
/// path are descended into. Symbolic links become kSymlink; sockets, FIFOs and
/// devices are left out. A root that is protected, or lies beneath a protected path,
/// or does not exist, gives nothing. Computed once per run for the fixed part.
std::vector<ViewEntry> view_of(const std::vector<std::string>& roots,
                               const std::vector<std::string>& protected_paths);

/// The system part every view shares: /usr, /bin, /sbin, /lib* and the parts of /etc
/// the loader, the C library and interpreters read (ld.so.*, passwd, group,
/// nsswitch.conf, localtime, alternatives, python3*, ...), minus `protected_paths`;
/// then /dev's harmless devices and links. The regular files of /etc that everyone
/// may read (up to 1 MiB each) are copied once, here, and written into each view's
/// root (kFile, the same mode less the write bits) instead of being bound: a mount
/// per file would cost each job a mount and its teardown. Any other file stays bound,
/// so the host's permissions still decide who reads it.
std::vector<ViewEntry> system_view(const std::vector<std::string>& protected_paths);

/// The same view with its entries beneath `root` (an absolute directory of the view,
/// such as "/etc") held on the host once instead of made in every view: `directory`
/// (an empty directory of the caller's, given mode 0755 here, beneath a protected path
/// so that no view shows it otherwise) receives each kFile's bytes with its mode, each
/// kSymlink, the directories between, and an empty directory or file as the mount
/// point of each kBind and kOver there. The result binds `directory` read-only at
/// `root` where the first such entry was, followed by those kBind and kOver entries,
/// in order (a view with nothing beneath `root` is returned as it is). A view then
/// costs each job one mount in place of a file, link or directory per entry (a few
/// system calls and an inode of the job's tmpfs each). False with `error` set ("PATH:
/// cannot hold the view's ROOT here: REASON") when `directory` cannot be written;
/// `*held_view` is then unchanged.
bool held_on_host(const std::vector<ViewEntry>& view, const std::string& root,
                  const std::string& directory, std::vector<ViewEntry>* held_view,
                  std::string* error);

/// What a confined child may reach.
struct Policy {
  /// An empty directory of the caller's (on the host it stays empty): each child
  /// mounts its view's tmpfs root there in its own mount namespace, then pivots to it.
  std::string staging;
  /// The shared, fixed part of the view (system_view()), then this child's own.
  const std::vector<ViewEntry>* fixed = nullptr;
  std::vector<ViewEntry> entries;
  /// The writable tmpfs (path in the view, its parents made), the child's cwd;
  /// its owner is the child's uid, mode 0700, size limits.disk_bytes.
  std::string work;
  Limits limits;
  /// The reaper, and so the whole namespace, is killed when the thread that called
  /// spawn_confined() exits (PR_SET_PDEATHSIG), as bubblewrap's --die-with-parent.
  bool die_with_parent = false;
};

struct SpawnRequest {
  std::string executable;  // as the view shows it; not looked up on PATH
  /// When set, a file of the view run from a descriptor (execveat) in place of
  /// `executable` (argv[0] still names it): the sealed copy of an executable.
  std::string exec_file;
  std::vector<std::string> argv;         // argv[0] included
  std::vector<std::string> environment;  // "NAME=value", exactly this
  int stdin_fd = -1;                     // dup2'ed onto 0, 1, 2 in the child
  int stdout_fd = -1;
  int stderr_fd = -1;
  const Policy* policy = nullptr;  // required
};

/// Starts the child confined and returns the pid of its namespace's reaper (PID 1,
/// in the caller's PID namespace), the leader of the process group the agent is in:
/// wait for that pid, signal that group. `*status_fd` receives a pipe (O_CLOEXEC,
/// O_NONBLOCK) from which read_agent_status() gives the agent's own wait status; it
/// becomes readable once nothing of the job runs any more, before the reaper itself
/// has exited (its exit, the namespaces' teardown, may be reaped later), and shows
/// end of file without a status when the reaper was killed. The caller closes it. Returns -1 with
/// `error` set ("cannot execute PATH: REASON", or what setup step failed, naming the path) when it
/// could not be started; no child is left behind then. Blocks until the agent has called execve.
pid_t spawn_confined(const SpawnRequest& request, int* status_fd, std::string* error);

/// spawn_confined() in two steps, so that a caller can have the next job's view
/// assembled while other agents run: prepare() starts the reaper, which assembles the
/// view, pivots into it and starts the agent, which confines itself and waits just
/// before execve; release() lets it go on. The view, the agent's confinement and what
/// the caller later reads from the reaper are those of spawn_confined(), which is
/// prepare() + release() + waiting for the setup's outcome. Not thread-safe; one owner.
class ConfinedChild {
 public:
  /// Starts the reaper without waiting for it; null with `error` set when it could not
  /// be started (no child is left behind then). `request.policy`, its entries and the
  /// bytes they point to must stay unchanged until setup() has said kStarted or
  /// kFailed, or this object is destroyed.
  static std::unique_ptr<ConfinedChild> prepare(const SpawnRequest& request, std::string* error);
  /// Waits, if the setup's outcome is not known yet, until the reaper no longer reads
  /// the caller's memory (killing a reaper that was never released; not reaping it).
  ~ConfinedChild();
  ConfinedChild(const ConfinedChild&) = delete;
  ConfinedChild& operator=(const ConfinedChild&) = delete;

  /// The reaper (spawn_confined()'s return value); the caller waits for it.
  pid_t pid() const;
  /// spawn_confined()'s `*status_fd`, handed over once; the caller closes it.
  int take_status_fd();
  /// Lets the agent start. False with `error` set when the reaper is gone.
  bool release(std::string* error);

  enum class Setup { kPending, kStarted, kFailed };
  /// Readable (poll) when setup() has news; -1 once its outcome is known.
  int setup_fd() const;
  /// Without blocking: kStarted once the agent has called execve (or the reaper
  /// ended without saying why: killed), kFailed with `error` set as spawn_confined()
  /// sets it (a setup step or execve failed; the reaper exits by itself), kPending
  /// before. Once the reaper has exited (or handed over the agent's exit), it is
  /// never kPending.
  Setup setup(std::string* error);

 private:
  struct State;
  explicit ConfinedChild(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

/// How the agent ended, as its reaper saw it.
struct AgentExit {
  int wait_status = 0;     // as waitpid() gives it
  bool disk_full = false;  // work/ had no free block left when the agent exited
};

/// The agent's exit, once the reaper has handed it over; false when there is none
/// yet (the pipe is non-blocking) or none at all (the reaper was killed: by a
/// timeout, say).
bool read_agent_status(int status_fd, AgentExit* exit);

/// The environment a confined agent gets: PATH (the caller's, else a default),
/// HOME and TMPDIR set to `home`, LANG, LANGUAGE and every LC_* copied from the
/// caller; nothing else (no PROOFLINE_* variable, no credentials).
std::vector<std::string> allowlisted_environment(const std::string& home);

}  // namespace proofline::sandbox
