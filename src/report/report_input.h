#pragma once
// What CLAIMS.md is rendered from: the ledger's registered claims and verdicts,
// their synthesized statuses and the ledger's tree head, gathered in one place so
// that rendering (claims_report.h) reads nothing itself.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "src/claims/plan.h"
#include "src/ledger/ledger.h"
#include "src/report/diff.h"
#include "src/report/synthesis.h"
#include "src/report/synthesis_input.h"

namespace proofline::report {

struct ReportInput {
  LedgerContents contents;            // registered claims and verdicts
  std::vector<ClaimStatus> statuses;  // synthesize(...) of the same contents
  /// Each claim's latest version as the claim loader validated it (its typed report
  /// section included), by id. A claim missing here (hand-built input) has its
  /// registered document's section read strictly instead: a malformed section is
  /// an error either way, never a silent fall-back to the generic plots. Their
  /// `document` is null (claims::claim_from_registered): `contents` holds it.
  std::map<std::string, claims::Claim> claims;
  ledger::TreeHead head;  // the ledger's tree head when the report was made
  std::string ledger_path;
  std::string generated_time;  // UTC ISO 8601
  std::string project_commit;
  std::string checkpoint_note;  // the latest signed checkpoint (C2SP note), when verified
  bool unverified = false;      // read with --unverified: said in the header
  /// The ledger size the previous report was written from (when known), and the
  /// claims whose status changed since then (diff.h): the report's summary names them.
  std::optional<std::uint64_t> previous_size;
  std::vector<StatusChange> changes;
};

/// Gathers a ReportInput from an open ledger (claims, verdicts, statuses, head), with
/// the current UTC time and this build's project commit; the claims are prepared on
/// `threads` threads (claim_inputs).
ReportInput gather_report_input(ledger::Ledger& ledger, const claims::PlanOptions& options,
                                int threads = 0);

}  // namespace proofline::report
