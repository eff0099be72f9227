#pragma once
// Running jobs as processes on this host (an Executor, executor.h).
//
// Up to `jobs` agents run at once (a ProcessSet serviced from the calling thread),
// each in a private directory of its own under the run directory holding its own
// copies of job.json and of the model and a work/ subdirectory (its cwd, HOME and
// TMPDIR), and, unless RunOptions::confine is off, confined (src/sandbox/sandbox.h):
// it can write only its work/, read neither the protected paths nor the run
// directory beyond its own inputs, and leaves no process behind. The agent binary,
// the model and the job document are hashed at launch; an agent or model that
// changed or vanished since planning is an ERROR outcome for that job, without
// running it.

#include <map>
#include <memory>
#include <string>

#include "src/orchestrator/executor.h"
#include "src/orchestrator/process.h"
#include "src/orchestrator/runner.h"
#include "src/sandbox/sandbox.h"

namespace proofline::orchestrator {

class LocalExecutor : public Executor {
 public:
  /// Jobs get their directories under `run_directory` (existing). Of `options` it
  /// reads jobs, timeout, kill_grace, the output limits, confine, limits and
  /// protected_paths (the run directory is protected too). Throws InputError when
  /// confinement is asked for and the kernel offers none.
  LocalExecutor(const RunOptions& options, std::string run_directory);
  ~LocalExecutor() override;

  std::size_t capacity() const override { return workers_; }
  void start(const ExecutorJob& job) override;
  std::vector<AgentOutcome> poll(std::chrono::milliseconds max_wait, int wake_fd) override;
  void cancel() override;
  const char* progress_label() const override { return "running"; }

 private:
  class LaunchHashes;

  const RunOptions& options_;
  const std::string run_directory_;
  std::size_t workers_;
  sandbox::Policy base_policy_;
  std::unique_ptr<sandbox::OpenedGrants> opened_grants_;
  nlohmann::json confinement_ = "unconfined";
  std::unique_ptr<LaunchHashes> launch_hashes_;
  ProcessSet processes_;
  std::map<ProcessSet::Id, AgentOutcome> running_;  // the outcome so far: ticket, provenance
  std::vector<AgentOutcome> refused_;               // never started; returned by the next poll
  std::size_t serial_ = 0;
};

}  // namespace proofline::orchestrator
