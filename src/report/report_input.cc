#include "src/report/report_input.h"

#include <ctime>

#include "src/claims/claim_registry.h"
#include "src/common/build_info.h"

namespace proofline::report {
namespace {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

}  // namespace

ReportInput gather_report_input(ledger::Ledger& ledger, const claims::PlanOptions& options) {
  ReportInput input;
  input.contents = read_ledger_contents(ledger);
  input.statuses = synthesize(claim_inputs(input.contents, options), input.contents.verdicts);
  claims::throw_unless_ok(ledger.CurrentHead(&input.head));
  input.ledger_path = ledger.path();
  input.generated_time = utc_now();
  input.project_commit = proofline::project_commit();
  return input;
}

}  // namespace proofline::report
