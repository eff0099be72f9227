#include "src/orchestrator/run_loop.h"

#include <algorithm>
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
  /// The job's lease, once taken ahead (lease_ahead); empty before.
  std::optional<ledger::LeaseGrant> lease;
};

// How long a finished job's verdict may wait for those of jobs finishing after it,
// to share their group commit (one transaction, checkpoint and fsync): about the time
// a trivial job takes, and nothing beside a job that measures anything.
constexpr std::chrono::milliseconds kGroupWait{2};

// How many pending jobs a run leases at once, per job it runs at a time: one
// transaction in place of one per job.
constexpr std::size_t kLeasesAheadPerWorker = 4;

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
  void lease_ahead();
  void release_pending_leases();
  void record(const std::vector<AgentOutcome>& outcomes);
  bool group_is_due() const;
  void commit_group();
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
  /// Judged verdicts of leased jobs, their group commit still to come (record()).
  std::vector<FinishedJob> group_;
  Clock::time_point group_since_;
  /// The jobs run at a time: a group of as many is committed without waiting.
  std::size_t group_size_ = 1;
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
      pending_.push_back({&job, c, prior, std::nullopt});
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
    const ledger::LeaseGrant& lease = *planned.lease;  // admit_pending leased it ahead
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

// Jobs that finish together share a group commit (verdict_recording.h), durable
// before any of them is reported as recorded: the verdicts judged here join the
// group, which is committed once it holds as many as run at a time, or nothing
// else runs, or its first verdict has waited kGroupWait. An ERROR this run does not
// record, and a job without a lease, go on their own.
void RunLoop::record(const std::vector<AgentOutcome>& outcomes) {
  try {
    for (const AgentOutcome& outcome : outcomes) {
      const auto found = started_.find(outcome.ticket);
      if (found == started_.end()) continue;  // not ours, or returned twice: never append twice
      const Started started = found->second;
      started_.erase(found);
      const Job& job = *started.planned.job;
      VerdictRecord verdict = judged(outcome, started);
      if (started.leased && (verdict.verdict != Verdict::kError || options_.record_errors)) {
        if (group_.empty()) group_since_ = Clock::now();
        group_.push_back({&job, std::move(verdict)});
      } else {
        append(job, verdict, started.leased);
      }
    }
    if (group_.empty() || !group_is_due()) return;
    // The next jobs start before the group's commit (its fsync), so that their agents
    // run while it waits for the disk. Nothing is reported as recorded before it is
    // durable, and the group's jobs are no longer running.
    admit_pending();
    commit_group();
  } catch (...) {
    // A group not recorded has given back its leases; the jobs still running go too.
    abandon_started();
    throw;
  }
}

bool RunLoop::group_is_due() const {
  return group_.size() >= group_size_ || started_.empty() ||
         Clock::now() - group_since_ >= kGroupWait;
}

void RunLoop::commit_group() {
  const std::vector<FinishedJob> group = std::move(group_);
  group_.clear();
  std::vector<bool> recorded;
  ledger::throw_unless_ok(append_verdicts_releasing_leases(leases(), group, &recorded));
  for (std::size_t i = 0; i < group.size(); ++i)
    counted(*group[i].job, group[i].verdict, recorded[i]);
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

// Leases the next pending jobs that have no lease yet, up to kLeasesAheadPerWorker per
// job run at a time, in one transaction. A job leased ahead may wait for every one
// before it to end, so its lease holds for as many time limits on another host.
void RunLoop::lease_ahead() {
  const std::size_t most = kLeasesAheadPerWorker * std::max<std::size_t>(1, executor_.capacity());
  std::vector<Planned*> batch;
  std::vector<const Job*> jobs;
  for (Planned& planned : pending_) {
    if (batch.size() == most) break;
    if (planned.lease || !planned.job->problem.empty()) continue;
    batch.push_back(&planned);
    jobs.push_back(planned.job);
  }
  if (batch.empty()) return;
  const std::int64_t ttl = lease_ttl_seconds(options_) *
                           static_cast<std::int64_t>(1 + batch.size() / agents_at_once(options_));
  std::vector<ledger::LeaseGrant> grants;
  ledger::throw_unless_ok(lease_jobs(leases(), jobs, options_.force, ttl, &grants));
  for (std::size_t i = 0; i < batch.size(); ++i) batch[i]->lease = std::move(grants[i]);
}

// Gives back the leases of pending jobs taken ahead and not started.
void RunLoop::release_pending_leases() {
  for (Planned& planned : pending_) {
    // Best effort while stopping, as abandon_started()'s.
    if (planned.lease && planned.lease->outcome == ledger::LeaseGrant::Outcome::kTaken)
      static_cast<void>(leases().release(job_key(*planned.job)));
    planned.lease.reset();
  }
}

// Cancels what was started and gives back its leases and those taken ahead: nothing
// of it is recorded, so a rerun runs it again.
void RunLoop::abandon_started() {
  executor_.cancel();
  for (const auto& [ticket, started] : started_) {
    // Best effort while stopping: a lease not given back is lost by this process's
    // exit on this host, and expires after its ttl on another.
    if (started.leased) static_cast<void>(leases().release(job_key(*started.planned.job)));
  }
  started_.clear();
  for (const FinishedJob& finished : group_)
    static_cast<void>(leases().release(job_key(*finished.job)));
  group_.clear();
  release_pending_leases();
}

// Starts pending jobs while there is room, unless the run is stopping.
void RunLoop::admit_pending() {
  while (!summary_.interrupted && !pending_.empty() && started_.size() < executor_.capacity()) {
    if (stop_ != nullptr && stop_->received() != 0) return;
    if (executor_.leases_jobs() && !pending_.front().lease && pending_.front().job->problem.empty())
      lease_ahead();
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
  group_size_ = agents_at_once(options_);
  while (!pending_.empty() || !started_.empty() || !group_.empty()) {
    admit_pending();
    if (!started_.empty() && stop.received() == 0) {
      progress_->update(summary_.recorded, started_.size(), summary_.errors, Clock::now() - begun);
      std::chrono::milliseconds wait = tick;
      if (!group_.empty())
        wait = std::max(
            std::chrono::milliseconds(0),
            std::chrono::ceil<std::chrono::milliseconds>(group_since_ + kGroupWait - Clock::now()));
      record(executor_.poll(std::min(wait, tick), stop.read_fd()));
    }
    // Due, or nothing left to wait for: finished jobs are recorded before anything stops.
    if (!group_.empty() && (group_is_due() || stop.received() != 0)) {
      try {
        commit_group();
      } catch (...) {
        abandon_started();
        throw;
      }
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
