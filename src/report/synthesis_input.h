#pragma once
// Gathering what the synthesis needs from a ledger and the files on disk: every
// registered claim's latest version, every verdict entry, the claim files as they
// are now, and the jobs each claim would plan now (to see changed agents and models).

#include <string>
#include <vector>

#include "src/claims/claim_registry.h"
#include "src/claims/plan.h"
#include "src/ledger/ledger.h"
#include "src/report/synthesis.h"

namespace proofline::report {

struct LedgerContents {
  std::vector<claims::RegisteredClaim> claims;  // in order of first registration
  std::vector<RecordedVerdict> verdicts;        // in ledger order
};

/// Reads claims and verdicts. Throws InputError naming the entry that cannot be read.
LedgerContents read_ledger_contents(ledger::Ledger& ledger);

/// What one claim's status is computed from, read through the claim index: the
/// claim `id`, the claims of its depends_on and theirs (every ancestor), and the
/// claims its explained_by names, each with the verdict entries of its jobs
/// (ledger::ClaimEntries::kClaimAndJobs: a verdict without an inputs_key, which no
/// `proofline run` writes, is left out). Claims in order of first registration,
/// verdicts in ledger order; every entry read is checked as the ledger's Options say.
/// The ClaimStatus synthesize gives `id` from it is the one it gives from
/// read_ledger_contents. No claims when `id` is not registered.
LedgerContents read_claim_contents(ledger::Ledger& ledger, const std::string& id);

/// The verdict entries of one claim (all versions), in ledger order.
std::vector<RecordedVerdict> verdicts_of(const LedgerContents& contents, const std::string& id);

/// One ClaimInput per registered claim: its latest version compiled, the hash of its
/// file on disk now, and its jobs planned with `options` (tolerate_missing is forced on).
/// When options has no default model, the embedded default's hash is used if this
/// build has it. Claims are prepared on `threads` threads (0: one per core); the
/// result is in the order of contents.claims either way.
std::vector<ClaimInput> claim_inputs(const LedgerContents& contents, claims::PlanOptions options,
                                     int threads = 0);

/// read_ledger_contents, claim_inputs and synthesize in one call.
std::vector<ClaimStatus> current_statuses(ledger::Ledger& ledger,
                                          const claims::PlanOptions& options);

}  // namespace proofline::report
