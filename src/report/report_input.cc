#include "src/report/report_input.h"

#include <string>
#include <utility>

#include "src/build_info/build_info.h"
#include "src/claims/claim_registry.h"
#include "src/common/utc_time.h"

namespace proofline::report {

ReportInput gather_report_input(ledger::Ledger& ledger, const claims::PlanOptions& options,
                                int threads) {
  ReportInput input;
  input.contents = read_ledger_contents(ledger);
  std::vector<ClaimInput> claims = claim_inputs(input.contents, options, threads);
  input.statuses = synthesize(claims, input.contents.verdicts);
  // Moved, not copied: the statuses hold what they need, and at 10^4 claims a copy
  // of every compiled claim was tens of megabytes.
  for (ClaimInput& claim : claims) {
    std::string id = claim.claim.id;
    input.claims.emplace(std::move(id), std::move(claim.claim));
  }
  claims::throw_unless_ok(ledger.current_head(&input.head));
  input.ledger_path = ledger.path();
  input.generated_time = utc_iso8601(std::chrono::system_clock::now(), UtcPrecision::kSeconds);
  input.project_commit = proofline::project_commit();
  return input;
}

}  // namespace proofline::report
