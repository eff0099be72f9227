#pragma once
// The one run loop (docs/design.md §1): every planned job either skipped, because the ledger
// already answers it, or started on an Executor (executor.h), judged with its
// claim's frozen rule and appended as one verdict entry, whichever executor ran it.
//
// For each job, in plan order:
//   - a verdict other than ERROR recorded for the same claim version and inputs_key
//     skips it (an ERROR is not a measurement, so it is retried), unless `force`;
//   - a job whose agent or model was gone at planning (Job::problem) is an ERROR of
//     its own, appended without starting anything;
//   - when the executor leases jobs, the job's lease is taken first: a job another
//     live run holds, or recorded meanwhile, is skipped; a dead holder's lease is
//     taken over (job_leases.h, JobLeases::take);
//   - the executor starts it, at most Executor::capacity() at once;
//   - its outcome is judged (judge_run) or made an ERROR (an AgentError) and
//     appended at once, so an interrupted run loses only what was still running; a
//     forced rerun names the verdict it repeats (rerun_of). An append the schema
//     refuses as a second decisive verdict (another run was first) counts as skipped.
//     With record_errors false an ERROR is only reported (on_job), never appended.
// SIGINT, SIGTERM and SIGHUP stop the starting of new jobs, cancel the started ones
// (Executor::cancel) and return with `interrupted` set; the previous handlers are
// restored on return.

#include <vector>

#include "src/ledger/ledger.h"
#include "src/orchestrator/executor.h"
#include "src/orchestrator/runner.h"

namespace proofline::orchestrator {

/// Runs `work` on `executor` as described above, reporting through options.on_job
/// and options.progress; of `options` it also reads force, timeout and kill_grace
/// (the lease's lifetime). summary.run_directory is left empty (the caller's).
/// Throws InputError when a claim's rule does not compile, or the ledger refuses a
/// lease or an append (started jobs are cancelled first).
RunSummary run_claims(const std::vector<ClaimJobs>& work, ledger::Ledger& ledger,
                      Executor& executor, const RunOptions& options);

}  // namespace proofline::orchestrator
