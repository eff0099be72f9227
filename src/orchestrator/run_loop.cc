#include "src/orchestrator/run_loop.h"

#include <deque>
#include <map>
#include <memory>

#include "src/ledger/status_error.h"
#include "src/orchestrator/judge.h"
#include "src/orchestrator/progress_line.h"
#include "src/orchestrator/stop_signals.h"
#include "src/orchestrator/verdict_recording.h"

namespace proofline::orchestrator {

// The vocabulary of claims/ (claims, jobs, verdict records).
using claims::Claim;
using claims::Job;
using claims::Verdict;
using claims::VerdictRecord;
namespace {

using Clock = std::chrono::steady_clock;

// How long a lease holds for a holder on another host: the agent's time limit and
// its kill grace, with a margin; a week when the agent has no limit.
std::int64_t lease_ttl_seconds(const RunOptions& options) {
  if (options.timeout.count() <= 0) return 7 * 24 * 3600;
  return std::chrono::duration_cast<std::chrono::seconds>(options.timeout + options.kill_grace)
             .count() +
         300;
}

struct Planned {
  const Job* job;
  std::size_t claim_index;
  const PriorVerdict* prior;  // null when not read, or nothing recorded
};

struct Started {
  Planned planned;
  std::optional<std::uint64_t> rerun_of;
  bool leased = false;
};

class RunLoop {
 public:
  RunLoop(const std::vector<ClaimJobs>& work, ledger::Ledger& ledger, Executor& executor,
          const RunOptions& options)
      : work_(work), ledger_(ledger), executor_(executor), options_(options) {}

  RunSummary run();

 private:
  void plan();
  void admit(const Planned& planned);
  void admit_pending();
  void record(const std::vector<AgentOutcome>& outcomes);
  VerdictRecord judged(const AgentOutcome& outcome, const Started& started) const;
  void append(const Job& job, const VerdictRecord& verdict, bool release_lease = false);
  void counted(const Job& job, const VerdictRecord& verdict, bool appended);
  void abandon_started();
  /// The job leases of ledger_, opened on first use (only an executor that leases
  /// jobs takes them).
  ledger::JobLeases& leases();

  const std::vector<ClaimJobs>& work_;
  ledger::Ledger& ledger_;
  std::unique_ptr<ledger::JobLeases> leases_;
  Executor& executor_;
  const RunOptions& options_;
  std::vector<PriorVerdicts> priors_;
  std::deque<Planned> pending_;
  std::map<std::uint64_t, Started> started_;
  std::uint64_t next_ticket_ = 1;
  std::optional<ProgressLine> progress_;
  StopSignals* stop_ = nullptr;
  RunSummary summary_;
};

ledger::JobLeases& RunLoop::leases() {
  if (!leases_) ledger::throw_unless_ok(ledger::JobLeases::open(ledger_, &leases_));
  return *leases_;
}

void RunLoop::plan() {
  // A forced run that leases learns what is recorded from the lease; reading every
  // verdict of the claim first would cost it a scan of the claim's history.
  const bool read_priors = !options_.force || !executor_.leases_jobs();
  if (read_priors) {
    std::vector<std::string> ids;
    for (const ClaimJobs& claim : work_) ids.push_back(claim.claim.id);
    ledger::throw_unless_ok(prior_verdicts_of(ledger_, ids, &priors_));
  } else {
    priors_.resize(work_.size());
  }
  for (std::size_t c = 0; c < work_.size(); ++c) {
    for (const Job& job : work_[c].jobs) {
      ++summary_.planned;
      const auto found = priors_[c].find({job.claim_version, job.inputs_key});
      const PriorVerdict* prior = found == priors_[c].end() ? nullptr : &found->second;
      if (!options_.force && prior && prior->measured) {
        ++summary_.skipped;
        if (options_.on_job) options_.on_job(job, skipped_record(job, *prior), true);
        continue;
      }
      pending_.push_back({&job, c, prior});
    }
  }
}

void RunLoop::admit(const Planned& planned) {
  const Job& job = *planned.job;
  if (!job.problem.empty()) {
    // Its agent or model is gone since registration: an ERROR for this job alone.
    VerdictRecord base = record_for(job);
    append(job, error_record(job.problem, std::move(base)));
    return;
  }
  Started started{planned, std::nullopt, false};
  if (executor_.leases_jobs()) {
    ledger::LeaseGrant lease;
    ledger::throw_unless_ok(
        lease_job(leases(), job, options_.force, lease_ttl_seconds(options_), &lease));
    if (lease.outcome != ledger::LeaseGrant::Outcome::kTaken) {
      ++summary_.skipped;
      if (options_.on_job) options_.on_job(job, leased_elsewhere_record(ledger_, job, lease), true);
      return;
    }
    started.leased = true;
    started.rerun_of = lease.decided_seq;
  } else if (options_.force && planned.prior && planned.prior->measured) {
    started.rerun_of = planned.prior->seq;
  }
  const std::uint64_t ticket = next_ticket_++;
  started_.emplace(ticket, started);
  try {
    executor_.start(ExecutorJob{ticket, &job, planned.prior});
  } catch (...) {
    abandon_started();
    throw;
  }
}

// The jobs of one poll finished together: their recorded verdicts are one group
// commit (verdict_recording.h), durable before any of them is reported as recorded.
// An ERROR this run does not record, and a job without a lease, go on their own.
void RunLoop::record(const std::vector<AgentOutcome>& outcomes) {
  std::vector<FinishedJob> group;
  try {
    for (const AgentOutcome& outcome : outcomes) {
      const auto found = started_.find(outcome.ticket);
      if (found == started_.end()) continue;  // not ours, or returned twice: never append twice
      const Started started = found->second;
      started_.erase(found);
      const Job& job = *started.planned.job;
      VerdictRecord verdict = judged(outcome, started);
      if (started.leased && (verdict.verdict != Verdict::kError || options_.record_errors)) {
        group.push_back({&job, std::move(verdict)});
      } else {
        append(job, verdict, started.leased);
      }
    }
    if (group.empty()) return;
    // The next jobs start before the group's commit (its fsync), so that their agents
    // run while it waits for the disk. Nothing is reported as recorded before it is
    // durable, and the group's jobs are no longer running.
    admit_pending();
    std::vector<bool> recorded;
    ledger::throw_unless_ok(append_verdicts_releasing_leases(leases(), group, &recorded));
    for (std::size_t i = 0; i < group.size(); ++i)
      counted(*group[i].job, group[i].verdict, recorded[i]);
  } catch (...) {
    // A group not recorded has given back its leases; the jobs still running go too.
    abandon_started();
    throw;
  }
}

VerdictRecord RunLoop::judged(const AgentOutcome& outcome, const Started& started) const {
  const Job& job = *started.planned.job;
  VerdictRecord base = record_for(job);
  base.provenance.confinement = claims::confinement_from_json(outcome.confinement);
  if (!outcome.host.empty()) base.provenance.host = outcome.host;
  base.provenance.job_sha256 = outcome.job_sha256;
  VerdictRecord verdict;
  if (const ProcessResult* run = std::get_if<ProcessResult>(&outcome.ended)) {
    const std::size_t c = started.planned.claim_index;
    verdict = judge_run(judge_context(work_[c].claim, job), *run, std::move(base));
  } else {
    verdict = error_record(std::get<AgentError>(outcome.ended).reason, std::move(base));
  }
  if (verdict.verdict == Verdict::kError)
    verdict.reason = with_job_paths_named(std::move(verdict.reason), outcome.job_paths);
  if (started.rerun_of) verdict.rerun_of = *started.rerun_of;
  return verdict;
}

// With `release_lease`, the append gives back the job's lease in its transaction.
void RunLoop::append(const Job& job, const VerdictRecord& verdict, bool release_lease) {
  if (verdict.verdict == Verdict::kError && !options_.record_errors) {
    // A development loop: the ERROR is reported, not recorded, and the job stays to do.
    if (release_lease) {
      ledger::throw_unless_ok(leases().release(job_key(job)));
    }
    ++summary_.errors;
    ++summary_.unrecorded_errors;
    if (options_.on_job) {
      if (progress_) progress_->clear();
      options_.on_job(job, verdict, false);
    }
    return;
  }
  bool recorded = false;
  ledger::throw_unless_ok(release_lease
                              ? append_verdict_releasing_lease(leases(), job, verdict, &recorded)
                              : append_verdict(ledger_, job, verdict, &recorded));
  counted(job, verdict, recorded);
}

void RunLoop::counted(const Job& job, const VerdictRecord& verdict, bool appended) {
  if (!appended) {
    ++summary_.skipped;  // another run recorded it first
    return;
  }
  ++summary_.recorded;
  if (verdict.verdict == Verdict::kError) ++summary_.errors;
  if (options_.on_job) {
    if (progress_) progress_->clear();
    options_.on_job(job, verdict, false);
  }
}

// Cancels what was started and gives back its leases: nothing of it is recorded, so
// a rerun runs it again.
void RunLoop::abandon_started() {
  executor_.cancel();
  for (const auto& [ticket, started] : started_) {
    // Best effort while stopping: a lease not given back is lost by this process's
    // exit on this host, and expires after its ttl on another.
    if (started.leased) static_cast<void>(leases().release(job_key(*started.planned.job)));
  }
  started_.clear();
}

// Starts pending jobs while there is room, unless the run is stopping.
void RunLoop::admit_pending() {
  while (!summary_.interrupted && !pending_.empty() && started_.size() < executor_.capacity()) {
    if (stop_ != nullptr && stop_->received() != 0) return;
    const Planned next = pending_.front();
    pending_.pop_front();
    admit(next);
    if (stop_ != nullptr && stop_->received() != 0) return;
  }
}

RunSummary RunLoop::run() {
  const Clock::time_point begun = Clock::now();
  plan();
  StopSignals stop;
  stop_ = &stop;
  progress_.emplace(options_.progress, summary_.planned - summary_.skipped,
                    executor_.progress_label());
  const auto tick = options_.progress ? std::chrono::milliseconds(250) : std::chrono::hours(1);
  while (!pending_.empty() || !started_.empty()) {
    admit_pending();
    if (!started_.empty() && stop.received() == 0) {
      progress_->update(summary_.recorded, started_.size(), summary_.errors, Clock::now() - begun);
      record(executor_.poll(tick, stop.read_fd()));
    }
    if (const int sig = stop.received(); sig != 0) {
      summary_.interrupted = true;
      summary_.signal = sig;
      summary_.not_run = started_.size() + pending_.size();
      abandon_started();
      pending_.clear();
    }
  }
  progress_->clear();
  summary_.elapsed = Clock::now() - begun;
  return summary_;
}

}  // namespace

RunSummary run_claims(const std::vector<ClaimJobs>& work, ledger::Ledger& ledger,
                      Executor& executor, const RunOptions& options) {
  RunLoop loop(work, ledger, executor, options);
  return loop.run();
}

}  // namespace proofline::orchestrator
