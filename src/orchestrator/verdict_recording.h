#pragma once
// The part of a run that does not depend on where the agents run, shared by both
// executors (runner.h, slurm_executor.h): the judge context of a job, which
// jobs the ledger already answers, and the verdict entry appended per job. Both
// executors therefore skip, judge and record a job the same way.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "src/claims/claim.h"
#include "src/claims/plan.h"
#include "src/claims/verdict_record.h"
#include "src/ledger/job_leases.h"
#include "src/ledger/ledger.h"
#include "src/orchestrator/judge.h"
#include "src/rules/rule.h"

namespace proofline::orchestrator {

/// The context `job` of `claim` is judged in: the claim's rule as compiled when the
/// claim was loaded (claims::CompiledRule), never compiled again. It points into
/// `claim`, which must outlive it.
JudgeContext judge_context(const claims::Claim& claim, const claims::Job& job);

/// What the ledger already holds for one (claim version, inputs_key).
struct PriorVerdict {
  bool any = false;                        // some verdict entry, ERROR included
  bool measured = false;                   // a verdict other than ERROR: the job need not run again
  std::optional<claims::Verdict> verdict;  // the latest such verdict, when measured
  std::uint64_t seq = 0;                   // and its ledger entry
};
using PriorVerdicts = std::map<std::pair<int, std::string>, PriorVerdict>;

/// Every verdict entry of `claim_id`, by (claim version, inputs_key), into *priors.
/// An unreadable payload does not count (that is verify's business). The ledger's
/// Status when it cannot be read, and a Corruption when an entry's stored unique
/// key is not the one its payload gives (claims::check_verdict_key).
ledger::Status prior_verdicts(ledger::Ledger& ledger, const std::string& claim_id,
                              PriorVerdicts* priors);

/// The prior_verdicts of each claim of `claim_ids`, in the same order. When they are
/// many for the ledger's size (at least one claim per kEntriesPerClaimRead entries),
/// the whole ledger is read once, its root checked once (O(n)), instead of each
/// claim through the claim index with an inclusion proof per entry; either way each
/// entry read is checked as the ledger's Options say, and each verdict's stored key
/// as prior_verdicts() checks it (the first bad entry in ledger order is named).
/// The ledger's Status when it cannot be read.
ledger::Status prior_verdicts_of(ledger::Ledger& ledger, const std::vector<std::string>& claim_ids,
                                 std::vector<PriorVerdicts>* priors);
/// Where one read of the whole ledger costs about as much as this many reads of one
/// claim (measured at 10^4 claims: about 2 µs an entry read whole, 60 µs a claim).
inline constexpr std::uint64_t kEntriesPerClaimRead = 32;

/// The record RunOptions::on_job receives for a job skipped because `prior`
/// measured it already.
claims::VerdictRecord skipped_record(const claims::Job& job, const PriorVerdict& prior);

/// Appends `verdict` as `job`'s verdict entry, unique under the key
/// claims::verdict_unique_key gives it. A record the ledger cannot store
/// (text that is not UTF-8, a non-finite number) is stored as an ERROR with the
/// reason instead. *recorded is false when the schema refuses it as a second
/// decisive verdict of the job (another run recorded it first; the Status is OK).
/// The ledger's Status when it refuses it for any other reason (a full disk:
/// kIoError).
ledger::Status append_verdict(ledger::Ledger& ledger, const claims::Job& job,
                              const claims::VerdictRecord& verdict, bool* recorded);

/// append_verdict() and the release of this process's lease on `job` in one
/// transaction (job_leases.h, append_verdict_releasing). The lease is given back
/// whatever happens: when *recorded is false (another run recorded the job first)
/// and before a failed Status is returned (the append's failure, else the release's).
ledger::Status append_verdict_releasing_lease(ledger::JobLeases& leases, const claims::Job& job,
                                              const claims::VerdictRecord& verdict, bool* recorded);

/// A job that has finished, with the verdict to record for it.
struct FinishedJob {
  const claims::Job* job = nullptr;
  claims::VerdictRecord verdict;
};

/// Group commit of jobs that finished together (job_leases.h,
/// append_verdicts_releasing): their verdicts appended and their leases
/// released in one transaction with one signed checkpoint, durable before this
/// returns. Element i of *recorded says whether jobs[i]'s verdict was recorded
/// (false: another run recorded that job first). When the schema refuses the group
/// because one of them was recorded meanwhile, each is recorded on its own, as
/// append_verdict_releasing_lease() does. On any other failure no verdict is
/// written, every lease is given back, and the append's Status is returned (naming
/// a release that failed too).
ledger::Status append_verdicts_releasing_leases(ledger::JobLeases& leases,
                                                const std::vector<FinishedJob>& jobs,
                                                std::vector<bool>* recorded);

/// `job`'s key in the ledger's verdict index and lease table.
ledger::JobKey job_key(const claims::Job& job);

/// Takes the leases of `jobs` before they are launched, in one transaction
/// (job_leases.h, take_many), each decided by the decisive verdicts
/// claims::decisive_key_prefix finds, and says in (*grants)[i] whether jobs[i]'s was
/// granted. `force` grants them even when a decisive verdict is recorded;
/// `ttl_seconds` bounds how long a holder on another host keeps them. The ledger's
/// Status when it fails (then no lease is taken).
ledger::Status lease_jobs(ledger::JobLeases& leases, const std::vector<const claims::Job*>& jobs,
                          bool force, std::int64_t ttl_seconds,
                          std::vector<ledger::LeaseGrant>* grants);

/// The record RunOptions::on_job receives for a job this run skips because of
/// `grant` (recorded meanwhile, or held by another live run).
claims::VerdictRecord leased_elsewhere_record(ledger::Ledger& ledger, const claims::Job& job,
                                              const ledger::LeaseGrant& grant);

}  // namespace proofline::orchestrator
