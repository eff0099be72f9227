#pragma once
// Running planned jobs and recording their verdicts (docs/design.md §1, agents/PROTOCOL.md):
// the options and summary of a run, and run_jobs(), the run loop (run_loop.h) over
// local processes (local_executor.h). The Slurm executor (slurm_executor.h) runs the
// same loop over batch jobs.
//
// A job is skipped when the ledger already holds a verdict other than ERROR with the
// same inputs_key for the same claim version (an ERROR is not a measurement, so it is
// retried); `force` runs everything again. One verdict entry is appended per finished
// job at once, so an interrupted run loses only the jobs that were still running.
// SIGINT, SIGTERM and SIGHUP during a run stop the launching of new jobs, kill the
// running agents' process groups and return with `interrupted` set; verdicts
// already appended stay, and a rerun completes the rest.

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "src/claims/claim.h"
#include "src/claims/plan.h"
#include "src/claims/verdict_record.h"
#include "src/ledger/ledger.h"
#include "src/sandbox/sandbox.h"

namespace proofline::orchestrator {

struct RunOptions {
  /// Agents running at once; 0 means the number of cores.
  int jobs = 0;
  /// Wall-clock limit per agent; zero means none.
  std::chrono::milliseconds timeout{std::chrono::minutes(10)};

  /// Time between SIGTERM and SIGKILL when an agent times out.
  std::chrono::milliseconds kill_grace{std::chrono::seconds(2)};
  std::size_t stdout_limit = 16u << 20;
  std::size_t stderr_tail_limit = 4096;
  /// Run jobs whose inputs already have a verdict.
  bool force = false;
  /// The run directory, existing: confined, it holds only the empty mount point of
  /// the jobs' views (local_executor.h); unconfined, one subdirectory per job. Empty:
  /// a fresh one from make_run_directory(""). It is removed at the end unless
  /// keep_run_directory, whatever modes an agent left in it.
  std::string run_directory;
  bool keep_run_directory = false;
  /// A progress line on stderr (the caller decides: a terminal, not a pipe).
  bool progress = false;
  /// Run every agent confined (src/sandbox). run_jobs() throws InputError before
  /// running anything when the kernel offers no confinement; false runs them as plain
  /// children with the allowlisted environment, recorded as "unconfined".
  bool confine = true;
  sandbox::Limits limits;
  /// Paths no confined agent is shown even where its folder or declared inputs hold
  /// them (ledger_protected_paths(), keys, reports); the run directory is added by
  /// run_jobs(). Everything else outside the view is not shown anyway (sandbox.h).
  std::vector<std::string> protected_paths;
  /// Append ERROR verdicts (false: report them through on_job only, for a
  /// development loop that should not leave ERROR entries behind; run_loop.h).
  bool record_errors = true;
  /// Called after each verdict is appended, and for each skipped job with the
  /// verdict already recorded (`skipped` true).
  std::function<void(const claims::Job&, const claims::VerdictRecord&, bool skipped)> on_job;
};

/// RunOptions::jobs as a count: the number of cores when it is 0 (at least 1).
std::size_t agents_at_once(const RunOptions& options);

/// One claim version's jobs (plan_jobs()).
struct ClaimJobs {
  claims::Claim claim;
  std::vector<claims::Job> jobs;
};

struct RunSummary {
  std::size_t planned = 0;
  std::size_t skipped = 0;
  std::size_t recorded = 0;           // verdict entries appended
  std::size_t errors = 0;             // of which ERROR (unrecorded ones included)
  std::size_t unrecorded_errors = 0;  // ERRORs not appended (RunOptions::record_errors)
  std::size_t not_run = 0;            // left for a rerun after an interruption
  bool interrupted = false;
  int signal = 0;  // SIGINT, SIGTERM or SIGHUP when interrupted
  std::string run_directory;
  std::chrono::steady_clock::duration elapsed{};
};

/// Creates a fresh run directory under `parent` (empty: $TMPDIR, else /tmp) and
/// returns its absolute path. Throws InputError naming the directory on failure.
std::string make_run_directory(const std::string& parent);

/// The files of a ledger an agent must never reach, as absolute paths: the ledger,
/// its -wal, -shm and -journal, and every file in its directory whose name starts
/// with the ledger's file name (LEDGER.key, LEDGER.vkey, ...); for a ledger path that
/// is a symbolic link, the same again for the file it names. Files created there
/// later are not shown anyway (sandbox.h view_of: a descended directory shows only
/// the entries it had).
std::vector<std::string> ledger_protected_paths(const std::string& ledger_path);

/// Runs every job not already recorded on this host (run_claims() over a
/// LocalExecutor in options.run_directory); appends one verdict entry per finished
/// job (kind verdict, the job's claim id, payload to_json(VerdictRecord)).
/// Throws InputError if the ledger refuses an append (running agents are killed).
RunSummary run_jobs(const std::vector<ClaimJobs>& work, ledger::Ledger& ledger,
                    const RunOptions& options);

/// The identity and provenance part of a job's verdict record (everything that is
/// known before the agent runs).
claims::VerdictRecord record_for(const claims::Job& job);

}  // namespace proofline::orchestrator
