#include "src/orchestrator/verdict_recording.h"

#include <vector>

#include "src/claims/verdict_key.h"
#include "src/common/canonical_json.h"
#include "src/ledger/status_error.h"
#include "src/orchestrator/runner.h"

namespace proofline::orchestrator {

using nlohmann::json;

JudgeContext judge_context(const claims::Claim& claim, const claims::Job& job) {
  JudgeContext context;
  context.rule = &claim.compiled->rule;
  context.declared = &claim.metrics;
  if (job.role == claims::Role::kSkeptic) {
    context.refutes_if = claim.compiled->refutes_if_of(job.roster_index);
  }
  return context;
}

ledger::Status prior_verdicts(ledger::Ledger& ledger, const std::string& claim_id,
                              PriorVerdicts* priors_out) {
  PriorVerdicts priors;
  ledger::Status key_status;
  const ledger::Status status = ledger.for_each(
      [&](const ledger::Entry& entry) {
        if (entry.kind != ledger::EntryKind::kVerdict) return true;
        try {
          const json payload = entry.payload_json();
          // Whether a job is decided is read from the payload; the key the ledger
          // holds it unique under must say the same.
          key_status = claims::check_verdict_key(entry, payload, ledger.path());
          if (!key_status.ok()) return false;
          PriorVerdict& prior =
              priors[{payload.value("claim_version", 0), payload.value("inputs_key", "")}];
          prior.any = true;
          const std::optional<claims::Verdict> verdict =
              claims::parse_verdict(payload.value("verdict", std::string()));
          if (verdict && verdict != claims::Verdict::kError) {
            prior = PriorVerdict{true, true, verdict, entry.seq};
          }
        } catch (const json::exception&) {
          // An unreadable payload is verify's business; it does not count here.
        }
        return true;
      },
      claim_id, ledger::ClaimEntries::kClaimAndJobs);
  if (!status.ok()) return status;
  if (!key_status.ok()) return key_status;
  *priors_out = std::move(priors);
  return status;
}

claims::VerdictRecord skipped_record(const claims::Job& job, const PriorVerdict& prior) {
  claims::VerdictRecord record = record_for(job);
  record.verdict = prior.verdict;
  record.reason =
      "already recorded in ledger entry " + std::to_string(prior.seq) + " (--force runs it again)";
  return record;
}

namespace {

// `verdict` as `job`'s verdict entry; a record the ledger cannot store becomes an
// ERROR with the reason.
ledger::NewEntry verdict_entry(const claims::Job& job, const claims::VerdictRecord& verdict) {
  json payload = verdict;
  try {
    canonical_json(payload);
  } catch (const std::exception& error) {
    // Whatever an agent reported, the job gets a verdict: this one.
    claims::VerdictRecord stored = error_record(
        std::string("the result cannot be stored in the ledger: ") + error.what(), verdict);
    stored.provenance.agent_name.clear();
    stored.provenance.agent_version.clear();
    payload = stored;
  }
  return claims::verdict_entry(job.claim_id, std::move(payload));
}

}  // namespace

ledger::Status append_verdict(ledger::Ledger& ledger, const claims::Job& job,
                              const claims::VerdictRecord& verdict, bool* recorded) {
  std::uint64_t seq = 0;
  const ledger::Status status = ledger.append(verdict_entry(job, verdict), &seq);
  *recorded = status.ok();
  return status.is_conflict() ? ledger::Status::success() : status;
}

ledger::Status append_verdict_releasing_lease(ledger::JobLeases& leases, const claims::Job& job,
                                              const claims::VerdictRecord& verdict,
                                              bool* recorded) {
  std::uint64_t seq = 0;
  const ledger::Status status =
      leases.append_verdict_releasing(job_key(job), verdict_entry(job, verdict), &seq);
  *recorded = status.ok();
  if (status.ok()) return status;
  // Nothing was written and the lease is still held: give it back, and say so when
  // that fails too (the append's own failure comes first).
  const ledger::Status released = leases.release(job_key(job));
  return status.is_conflict() ? released : status;
}

ledger::Status append_verdicts_releasing_leases(ledger::JobLeases& leases,
                                                const std::vector<FinishedJob>& jobs,
                                                std::vector<bool>* recorded) {
  std::vector<ledger::JobVerdict> group;
  group.reserve(jobs.size());
  for (const FinishedJob& finished : jobs) {
    group.push_back({job_key(*finished.job), verdict_entry(*finished.job, finished.verdict)});
  }
  std::vector<std::uint64_t> seqs;
  const ledger::Status status = leases.append_verdicts_releasing(group, &seqs);
  if (status.ok()) {
    recorded->assign(jobs.size(), true);
    return status;
  }
  if (status.is_conflict()) {
    // One of them was recorded by another run meanwhile: each on its own decides.
    recorded->clear();
    recorded->reserve(jobs.size());
    for (const FinishedJob& finished : jobs) {
      bool one = false;
      const ledger::Status alone =
          append_verdict_releasing_lease(leases, *finished.job, finished.verdict, &one);
      if (!alone.ok()) return alone;
      recorded->push_back(one);
    }
    return ledger::Status::success();
  }
  // Nothing was written and every lease is still held: give them back. The
  // append's failure is the one returned; a release that fails too is said in it.
  std::string also;
  for (const ledger::JobVerdict& job : group) {
    const ledger::Status released = leases.release(job.job);
    if (!released.ok() && also.empty())
      also = "; releasing the leases failed too: " + released.message();
  }
  if (also.empty()) return status;
  return status.is_corruption()
             ? ledger::Status::corruption(status.message() + also, status.bad_seq())
         : status.is_io_error() ? ledger::Status::io_error(status.message() + also)
                                : status;
}

ledger::JobKey job_key(const claims::Job& job) {
  return {job.claim_id, job.claim_version, job.inputs_key};
}

ledger::Status lease_job(ledger::JobLeases& leases, const claims::Job& job, bool force,
                         std::int64_t ttl_seconds, ledger::LeaseGrant* grant) {
  ledger::LeaseRequest request;
  request.ttl_seconds = ttl_seconds;
  request.decided_key_prefix = claims::decisive_key_prefix(job.claim_version, job.inputs_key);
  request.even_if_decided = force;
  return leases.take(job_key(job), request, grant);
}

claims::VerdictRecord leased_elsewhere_record(ledger::Ledger& ledger, const claims::Job& job,
                                              const ledger::LeaseGrant& grant) {
  if (grant.outcome == ledger::LeaseGrant::Outcome::kDecided && grant.decided_seq) {
    PriorVerdict prior{true, true, std::nullopt, *grant.decided_seq};
    ledger::Entry entry;
    if (ledger.get(*grant.decided_seq, &entry).ok()) {
      const json payload = json::parse(entry.payload, nullptr, false);
      // The lease found the entry by its stored key: the payload must agree.
      const ledger::Status key = claims::check_verdict_key(entry, payload, ledger.path());
      ledger::throw_unless_ok(key);
      if (payload.is_object() && payload.contains("verdict") && payload["verdict"].is_string())
        prior.verdict = claims::parse_verdict(payload["verdict"].get<std::string>());
    }
    return skipped_record(job, prior);
  }
  claims::VerdictRecord record = record_for(job);
  record.reason = "being run by another proofline run (" + grant.holder + ")";
  return record;
}

}  // namespace proofline::orchestrator
