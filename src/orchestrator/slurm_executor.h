#pragma once
// Running planned jobs on a Slurm cluster (DESIGN §8; README "Running on a cluster").
//
// Each job becomes one batch job (`sbatch`, found on PATH) whose script runs the
// agent exactly as the local executor does and leaves its outcome in a spool
// directory (spool.h). This process stays the single writer: it polls the spool and
// the queue (`squeue`), judges each finished result with the frozen rule and
// appends one verdict, the same record the local runner would append for the same
// agent output. Jobs that end without a result are judged from their Slurm state:
//   CANCELLED               → ERROR "... was cancelled (scancel) ..."
//   NODE_FAIL, BOOT_FAIL,   → submitted again, up to SlurmOptions::max_retries times,
//   PREEMPTED                 then ERROR naming the state
//   TIMEOUT, OUT_OF_MEMORY,  → ERROR naming the state and the batch script's output
//   FAILED, anything else
// An interrupted run (SIGINT, SIGTERM) leaves its batch jobs queued or running: a
// rerun with the same spool ingests what finished meanwhile (each result at most
// once), adopts jobs still in the queue, and submits only what is missing.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "ledger/ledger.h"
#include "orchestrator/runner.h"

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

/// The run directory for a Slurm run, SPOOL/run: plan with
/// PlanOptions::default_model_path = default_model_path_in(slurm_run_directory(...))
/// so that compute nodes find the embedded default model there. It is kept.
std::string slurm_run_directory(const SlurmOptions& slurm);

/// What run_jobs() does, through Slurm: skips recorded jobs the same way, appends
/// one verdict per finished job, reports through options.on_job and
/// options.progress. options.run_directory must be on the shared file system too
/// when a job uses the embedded default model (it is written there); empty means
/// slurm_run_directory(slurm), and it is never removed (options.keep_run_directory
/// is ignored). options.jobs is ignored (Slurm decides how many run at once).
/// Throws InputError before submitting anything when Slurm is not usable.
RunSummary run_jobs_on_slurm(const std::vector<ClaimJobs>& work, ledger::Ledger& ledger,
                             const RunOptions& options, const SlurmOptions& slurm);

}  // namespace proofline::orchestrator
