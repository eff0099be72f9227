#pragma once
// Running agent executables as child processes (agents/PROTOCOL.md §2).
//
// A child is started from an executable path and an argv — never through a shell —
// in its own process group, with stdin from /dev/null and its working directory set
// to a directory the caller created. Unconfined (ProcessSpec::confinement null) it is
// started with posix_spawn and gets the given environment or the parent's; confined,
// with sandbox::ConfinedChild (src/sandbox/sandbox.h; `held`: its view is assembled
// at start() and its agent runs at release()), which runs it in its own PID
// namespace under a reaper (the pid we hold), so that when it exits or is killed the
// kernel kills every process it left, setsid or not. Its stdout is captured up to a size limit, the
// tail of its stderr is kept, and a wall-clock time limit kills the whole process group (SIGTERM,
// then SIGKILL after a grace period). When the agent itself exits, whatever is left of its process
// group is killed too. Unconfined, a descendant that leaves the group with setsid escapes that;
// confined, none can.
//
// Many children run at once from one thread: a ProcessSet polls every child's two
// pipes and its pidfd (Linux ≥ 5.3) in one poll() call. One thread suffices because
// the orchestrator's own work per job (validate, evaluate, append) takes
// milliseconds, far less than an agent; it also keeps the ledger single-writer and
// makes Ctrl-C handling a matter of one more file descriptor in the poll set.

#include <chrono>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/sandbox/sandbox.h"

namespace proofline::orchestrator {

struct ProcessSpec {
  /// Path of the executable (absolute, or relative to the caller's cwd). It is not
  /// looked up on PATH.
  std::string executable;
  /// Arguments after argv[0] (argv[0] is the executable path).
  std::vector<std::string> arguments;
  /// Working directory of the child; must exist (confined: Policy::work, in its view).
  std::string working_directory;
  /// Wall-clock limit from spawn; zero or negative means none.
  std::chrono::milliseconds timeout{0};
  /// Time between SIGTERM and SIGKILL on timeout.
  std::chrono::milliseconds kill_grace{1000};
  /// Bytes of stdout kept; one more byte kills the child (kOutputLimit).
  std::size_t stdout_limit = 16u << 20;
  /// Bytes kept from the end of stderr.
  std::size_t stderr_tail_limit = 4096;
  /// The child's environment, "NAME=value" each; unset: the parent's.
  std::optional<std::vector<std::string>> environment;
  /// Confined: run from a descriptor of this file of the view (SpawnRequest::exec_file).
  std::string exec_file;
  /// When set, the child starts confined under this policy, which (with the bytes its
  /// entries point to) must stay unchanged until the child is returned by wait().
  const sandbox::Policy* confinement = nullptr;
  /// Confined only: start() has the view assembled, and the agent starts at
  /// ProcessSet::release() (the time limit counts from then).
  bool held = false;
};

enum class Termination {
  kExited,       // the agent exited on its own; see exit_code
  kSignaled,     // the agent was killed by a signal it did not get from us
  kTimedOut,     // the time limit expired; the process group was killed
  kOutputLimit,  // stdout exceeded stdout_limit; the process group was killed
  kSpawnFailed,  // the child could not be started (missing, not executable, ...); see error
  kCancelled,    // ProcessSet::kill_all() ended it (the run was interrupted)
};
/// "exited", "signaled", "timed out", "output limit", "spawn failed", "cancelled".
const char* to_string(Termination termination);

struct ProcessResult {
  Termination termination = Termination::kExited;
  int exit_code = -1;       // when the leader exited normally, else -1
  int signal = 0;           // the signal that ended the leader, else 0
  std::string stdout_text;  // at most stdout_limit bytes
  std::string stderr_tail;  // at most stderr_tail_limit bytes, the end of stderr
  std::string error;        // for kSpawnFailed: "cannot execute PATH: REASON"
  bool disk_full = false;   // confined: its work/ tmpfs was full when it exited
  std::chrono::system_clock::time_point start_time;
  std::chrono::system_clock::time_point end_time;
  std::chrono::steady_clock::duration wall_time{};
  /// The limits it ran under (copied from the spec, for messages).
  std::chrono::milliseconds timeout{0};
  std::size_t stdout_limit = 0;

  /// The shell convention: the exit code, or 128 + signal number, or -1 if the
  /// child never ran.
  int exit_status() const;
};

/// Children running concurrently, serviced from the calling thread. Not
/// thread-safe. Destroying a set kills and reaps every child still in it.
class ProcessSet {
 public:
  using Id = std::uint64_t;

  ProcessSet();
  ~ProcessSet();
  ProcessSet(const ProcessSet&) = delete;
  ProcessSet& operator=(const ProcessSet&) = delete;

  /// Starts a child. A spawn failure is not thrown: the child is finished at once
  /// with kSpawnFailed and is returned by the next wait().
  Id start(const ProcessSpec& spec);

  /// Lets a child started `held` run its agent; nothing for any other child.
  void release(Id id);

  /// Children started and not yet returned by wait().
  std::size_t size() const;

  /// Waits until at least one child has finished, `wake_fd` (if >= 0) is readable,
  /// or `max_wait` has passed, servicing pipes and time limits meanwhile. Returns
  /// the children that finished, each once.
  std::vector<std::pair<Id, ProcessResult>> wait(std::chrono::milliseconds max_wait,
                                                 int wake_fd = -1);

  /// Kills every child's process group with SIGKILL, reaps them and returns their
  /// results (kCancelled unless they had already finished otherwise).
  std::vector<std::pair<Id, ProcessResult>> kill_all();

 private:
  struct Child;
  void reap_exiting(bool blocking);

  Id next_id_ = 1;
  std::map<Id, std::unique_ptr<Child>> children_;
  /// Confined children whose agent has ended (sandbox.h: nothing of the job runs)
  /// and whose reaper, still tearing its namespaces down, is reaped when it is done.
  std::vector<pid_t> exiting_;
};

/// Runs one child to completion (a ProcessSet of one).
ProcessResult run_process(const ProcessSpec& spec);

}  // namespace proofline::orchestrator
