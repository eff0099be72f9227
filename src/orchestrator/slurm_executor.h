#pragma once
// Running planned jobs on a Slurm cluster (docs/design.md §8; README "Running on a cluster"):
// an Executor (executor.h) for the run loop (run_loop.h).
//
// The jobs a run starts are submitted together at its next poll, as one
// `sbatch --array` per MaxArraySize tasks (the cluster's limit, read with scontrol),
// so 10^4 jobs take at most 10 submissions; a task runs SlurmOptions::jobs_per_task
// jobs one after another, each committed to the spool on its own. Each array task runs the batch
// script, which runs the agent exactly as the local executor does and leaves its outcome in a spool
// directory (spool.h). This process stays the single writer: it polls the spool and
// the tasks' states (squeue; sacct for tasks squeue no longer lists, where the
// cluster keeps accounting), and the run loop judges each finished result with the
// frozen rule and appends one verdict, the same record the local executor would give
// the same agent output. Tasks that end without a result are judged from their state:
//   CANCELLED               → ERROR "Slurm job A_I was cancelled (scancel) ..."
//   NODE_FAIL, BOOT_FAIL,   → submitted again, up to SlurmOptions::max_retries times,
//   PREEMPTED                 then ERROR naming the state
//   TIMEOUT, OUT_OF_MEMORY,  → ERROR naming the state and the batch script's output
//   FAILED, anything else
// An interrupted run (SIGINT, SIGTERM) leaves its batch jobs queued or running: a
// rerun with the same spool ingests what finished meanwhile (each result at most
// once), adopts tasks still in the queue, and submits only what is missing. Unless
// RunOptions::confine is off, the batch script runs each agent through
// proofline-confine (src/sandbox/launcher_main.cc, beside this program) on the
// compute node, which confines it as a local run does and records the confinement
// that ran in the result; batch jobs are not leased: the spool is the record of who
// runs them. A damaged result (a file vanished, or a FIFO: read without blocking)
// is that job's ERROR.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "src/ledger/ledger.h"
#include "src/orchestrator/executor.h"
#include "src/orchestrator/runner.h"
#include "src/orchestrator/slurm_queue.h"
#include "src/orchestrator/spool.h"

namespace proofline::orchestrator {

struct SlurmOptions {
  /// sbatch --partition; empty: the cluster's default partition.
  std::string partition;
  /// The spool directory; it must be visible at the same path on the compute nodes.
  /// Empty: "proofline-spool" in the current directory.
  std::string spool_directory;
  /// Passed to sbatch before the script, in order (e.g. "--account=x", "--qos=y").
  std::vector<std::string> sbatch_arguments;
  /// Resubmissions of a job whose node failed (NODE_FAIL, BOOT_FAIL, PREEMPTED).
  int max_retries = 2;
  /// Tasks per sbatch --array; 0: the cluster's MaxArraySize.
  std::size_t max_array_size = 0;
  /// Jobs one array task runs one after another, each confined and each with its
  /// own result, time limit and verdict (a failure or timeout stays that job's):
  /// fewer, longer Slurm steps for cheap jobs. At least 1.
  std::size_t jobs_per_task = 1;
  /// How often the spool and the queue are polled.
  std::chrono::milliseconds poll_interval{1000};
  /// How long a job that left the queue may take for its result to show in the
  /// spool (a network file system's attribute cache) before it is judged from its
  /// Slurm state alone.
  std::chrono::milliseconds result_grace{std::chrono::seconds(5)};
};

/// The Slurm client programs, as absolute paths.
struct SlurmTools {
  std::string sbatch;
  std::string squeue;
  std::string scontrol;
  std::string sinfo;
  std::string sacct;  // empty when not installed
};

/// Finds sbatch, squeue, scontrol and sinfo on $PATH and checks that the controller
/// answers (`scontrol ping`) and that `partition` (if not empty) exists. Throws
/// InputError with one line saying what is missing, before anything is submitted.
SlurmTools check_slurm(const std::string& partition);

/// The sbatch --time value, in whole minutes, for an agent time limit plus the
/// grace before SIGKILL: rounded up, plus one minute for the batch script itself,
/// so the batch script's own limit always fires first. 0 for no limit.
std::int64_t slurm_time_limit_minutes(std::chrono::milliseconds timeout,
                                      std::chrono::milliseconds kill_grace);

/// The absolute path of the spool directory these options name ("proofline-spool"
/// in the current directory when empty).
std::string slurm_spool_directory(const SlurmOptions& slurm);

/// The run directory for a Slurm run, SPOOL/run: plan with the default model
/// written there (run_plan.h) so that compute nodes find it. It is kept.
std::string slurm_run_directory(const SlurmOptions& slurm);

/// Jobs as Slurm array tasks, as described above. Used from one thread.
class SlurmExecutor : public Executor {
 public:
  /// Opens the spool (creating it) and reads what previous runs submitted through
  /// it. Of `options` it reads timeout, kill_grace, the output limits, confine,
  /// limits and protected_paths. Throws EnvironmentError when confinement is asked
  /// for and the launcher is missing.
  SlurmExecutor(const RunOptions& options, const SlurmOptions& slurm, SlurmTools tools);
  ~SlurmExecutor() override;

  std::size_t capacity() const override;
  void start(const ExecutorJob& job) override;
  std::vector<AgentOutcome> poll(std::chrono::milliseconds max_wait, int wake_fd) override;
  void cancel() override;
  bool leases_jobs() const override { return false; }
  const char* progress_label() const override { return "in Slurm"; }

  /// sbatch calls made so far.
  std::size_t submissions() const { return submissions_; }

 private:
  struct Tracked;
  struct Attempts {
    std::optional<TaskId> task;  // the latest
    std::string name;            // its array's job name
    std::size_t count = 0;
  };

  void submit_waiting();
  void submit_array(const std::vector<std::uint64_t>& tickets);
  std::size_t array_size_limit();
  TaskStates read_states(const std::vector<TaskId>& wanted);
  void check(Tracked& tracked, const TaskStates& states, const std::set<std::string>& committed);
  void ingest(Tracked& tracked, const SpoolResult& result);
  void fail(Tracked& tracked, const std::string& reason);
  std::string batch_output_line(const TaskId& task) const;
  std::vector<std::string> launch_arguments(const claims::Job& job) const;

  const RunOptions& options_;
  const SlurmOptions& slurm_;
  const SlurmTools tools_;
  const Spool spool_;
  std::string launcher_;                      // proofline-confine, when confined
  std::map<std::string, Attempts> attempts_;  // by inputs_key, from the spool
  std::map<std::uint64_t, std::unique_ptr<Tracked>> tracked_;
  std::vector<std::uint64_t> waiting_;  // tickets to submit at the next poll
  std::vector<AgentOutcome> ready_;
  std::optional<TaskStates> initial_states_;
  std::optional<std::chrono::steady_clock::time_point> last_query_;
  std::size_t max_array_size_ = 0;
  bool sacct_usable_;
  std::size_t submissions_ = 0;
};

/// The run loop (run_claims) over a SlurmExecutor: skips recorded jobs, appends
/// one verdict per finished job, reports through options.on_job and
/// options.progress. options.run_directory must be on the shared file system too
/// when a job uses the embedded default model; empty means
/// slurm_run_directory(slurm), and it is never removed (options.keep_run_directory
/// is ignored). options.jobs is ignored (Slurm decides how many run at once).
/// Throws InputError before submitting anything when Slurm is not usable.
RunSummary run_jobs_on_slurm(const std::vector<ClaimJobs>& work, ledger::Ledger& ledger,
                             const RunOptions& options, const SlurmOptions& slurm);

}  // namespace proofline::orchestrator
