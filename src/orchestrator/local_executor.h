#pragma once
// Running jobs as processes on this host (an Executor, executor.h).
//
// Up to `jobs` agents run at once (a ProcessSet serviced from the calling thread).
// Confined (src/sandbox/sandbox.h, unless RunOptions::confine is off), each sees an
// allowlisted view assembled in memory: the system part (built once per run; from the
// run's eighth job on, its /etc files written once to the run directory and bound in
// each view, fixed_view_for_next_job()), its folder and declared inputs minus the
// protected paths, its own job.json and model copy in RUN/job, and RUN/job/work (cwd,
// HOME, TMPDIR), a tmpfs of --disk-limit and the only place it may write; the agent
// that runs is the sealed copy of the bytes hashed at launch. Nothing of a job is
// written to the host's disk, and nothing is left to remove. Unconfined, each job gets
// a directory of its own under the run directory with the same files. The agent
// binary and the model are hashed at launch from the bytes read; an agent or model
// that changed or vanished since planning is an ERROR outcome for that job, without
// running it, and so is an agent that filled its work/.
//
// Confined, as many jobs again as run are prepared ahead: their reapers assemble the
// views while the running agents work, and a prepared job's agent starts the moment
// a running one ends (its time limit counts from then). So capacity() is twice
// `jobs`, and never more than `jobs` agents run at once.

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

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

  std::size_t capacity() const override { return options_.confine ? 2 * workers_ : workers_; }
  void start(const ExecutorJob& job) override;
  std::vector<AgentOutcome> poll(std::chrono::milliseconds max_wait, int wake_fd) override;
  void cancel() override;
  const char* progress_label() const override { return "running"; }

 private:
  class SealedAgents;
  struct ConfinedView;

  void start_confined(const ExecutorJob& given, AgentOutcome outcome,
                      const std::string& agent_bytes, const std::string& model_bytes);
  void start_unconfined(const ExecutorJob& given, AgentOutcome outcome,
                        const std::string& model_bytes);
  ProcessSpec base_spec() const;
  const std::vector<sandbox::ViewEntry>& fixed_view_for_next_job();
  void release_prepared();
  std::vector<std::pair<std::string, std::string>> shown_job_paths(const std::string& job_directory,
                                                                   const std::string& model_name,
                                                                   const claims::Job& job) const;

  const RunOptions& options_;
  const std::string run_directory_;
  std::size_t workers_;
  /// Confined: the view's fixed part and the protected set, built once per run.
  std::vector<sandbox::ViewEntry> system_view_;
  std::vector<std::string> protected_;
  // "script PATH" or "binary PATH" -> the view of the agent's folder.
  std::map<std::string, std::vector<sandbox::ViewEntry>> folders_;
  std::string staging_;
  /// The system part with its /etc held on the host (fixed_view_for_next_job()), and
  /// that directory of the run's, removed with this executor; empty until then.
  std::vector<sandbox::ViewEntry> held_view_;
  std::string held_etc_;
  bool tried_holding_ = false;
  std::size_t confined_started_ = 0;
  static constexpr std::size_t kJobsBeforeHolding = 8;
  nlohmann::json confinement_ = "unconfined";
  std::unique_ptr<SealedAgents> sealed_agents_;
  /// What a confined child's reaper reads while it assembles the view; kept until the
  /// child is returned (declared before processes_, which outlives no reaper).
  std::map<ProcessSet::Id, std::unique_ptr<ConfinedView>> views_;
  ProcessSet processes_;
  std::deque<ProcessSet::Id> prepared_;             // confined, view assembled, agent not started
  std::size_t agents_ = 0;                          // children started and not yet returned
  std::map<ProcessSet::Id, AgentOutcome> running_;  // the outcome so far: ticket, provenance
  std::vector<AgentOutcome> refused_;               // never started; returned by the next poll
  std::size_t serial_ = 0;
};

}  // namespace proofline::orchestrator
