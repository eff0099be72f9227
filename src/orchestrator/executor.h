#pragma once
// Where agents run: the seam between the run loop (run_loop.h) and the machinery
// that starts agents, in the manner of LevelDB's Env.
//
// The run loop decides which jobs run (it plans, skips what the ledger answers,
// takes leases), judges what comes back and appends the verdicts; an Executor only
// starts jobs and reports how each ended. Three implement it: LocalExecutor
// (local_executor.h, a process pool on this host, confined or not), SlurmExecutor
// (slurm_executor.h, batch jobs through a spool) and the in-process one of the run
// loop's tests. An Executor is used from one thread.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "src/claims/plan.h"
#include "src/orchestrator/process.h"
#include "src/orchestrator/verdict_recording.h"

namespace proofline::orchestrator {

/// One job handed to an executor. `ticket` names it in the outcome; `job` and
/// `prior` stay valid until that outcome is returned (or the executor is cancelled).
struct ExecutorJob {
  std::uint64_t ticket = 0;
  const claims::Job* job = nullptr;
  /// What the ledger held for the job when the run was planned, or null when the run
  /// did not read it (a forced local run: the lease says what is recorded).
  const PriorVerdict* prior = nullptr;
};

/// Why a job ended without a run, for a reason the executor knows better than a
/// process status (the agent did not start, or ended without a measurement): an
/// ERROR with this reason.
struct AgentError {
  std::string reason;
};

/// How one job ended, as an executor saw it: `ended` holds either the agent's run
/// (it ran, or at least was started: judge_run() judges it) or an AgentError, never
/// both; a default AgentOutcome is an AgentError with no reason.
struct AgentOutcome {
  std::uint64_t ticket = 0;
  std::variant<AgentError, ProcessResult> ended;
  /// Provenance the executor knows: the host the agent ran on (empty: this host),
  /// its confinement (sandbox::describe(), or "unconfined"), and the SHA-256 of the
  /// job document it was handed (empty when none was).
  std::string host;
  nlohmann::json confinement = "unconfined";
  std::string job_sha256;
  /// Paths that exist only while the job runs (its job directory, in the agent's view
  /// or on the host), each with the name a reader of the verdict is shown instead: an
  /// ERROR's reason quotes the agent's stderr, which names them, and they are gone by
  /// the time anyone reads it. Longest first, so that a file is named before its folder.
  std::vector<std::pair<std::string, std::string>> job_paths;
};

class Executor {
 public:
  virtual ~Executor() = default;

  /// Jobs that may be started and not yet returned by poll() at once; the run loop
  /// never exceeds it.
  virtual std::size_t capacity() const = 0;

  /// Takes the job. Its outcome is returned once by a later poll(), unless the run
  /// is cancelled first. A job that cannot start is an outcome too, never a throw;
  /// start() throws InputError only when the executor itself is broken (a job
  /// directory that cannot be created, a batch system that refuses submissions).
  virtual void start(const ExecutorJob& job) = 0;

  /// Waits at most `max_wait`, or until `wake_fd` (when >= 0) is readable, for jobs
  /// to end, and returns the outcomes of those that did (possibly none).
  virtual std::vector<AgentOutcome> poll(std::chrono::milliseconds max_wait, int wake_fd) = 0;

  /// The run was interrupted: every job started and not yet returned is abandoned
  /// (a local agent is killed; a batch job is left to the batch system, for a rerun
  /// to collect). Its outcome is never returned.
  virtual void cancel() = 0;

  /// Whether the run loop leases each job in the ledger before starting it, so
  /// that concurrent runs never start the same job twice (job_leases.h, JobLeases::take).
  virtual bool leases_jobs() const { return true; }

  /// The word after the count on the progress line: "running", "in Slurm".
  virtual const char* progress_label() const = 0;
};

}  // namespace proofline::orchestrator
