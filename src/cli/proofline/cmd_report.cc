// proofline report: CLAIMS.md and its plots from the ledger.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/command_registry.h"
#include "ledger/ledger.h"
#include "ledger_access.h"
#include "orchestrator/claim_registry.h"
#include "report/claims_report.h"

namespace proofline::cli {
namespace {

struct ReportArgs {
  std::string ledger;
  std::string output = "CLAIMS.md";
  bool no_plots = false;
  bool unverified = false;
};

void run_report(const ReportArgs& args) {
  std::string checkpoint;
  std::unique_ptr<ledger::Ledger> ledger =
      open_verified(ledger::resolve_ledger_path(args.ledger), args.unverified, &checkpoint);
  report::ReportOptions report_options;
  report_options.plots = !args.no_plots;
  report::ReportInput input = report::gather_report_input(*ledger, orchestrator::PlanOptions{});
  input.checkpoint_note = checkpoint;
  input.unverified = args.unverified;
  report::write_claims_report(args.output, input, report_options);
  std::cout << "wrote " << args.output << " (" << input.statuses.size() << " claims, ledger head "
            << input.head.size << ":" << to_hex(input.head.root) << ")\n";
}

void add_report(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* command =
      app.add_subcommand("report", "Write CLAIMS.md (and plots/ beside it) from the ledger");
  add_ledger_option(*command, &args->ledger);
  add_unverified_option(*command, &args->unverified);
  command->add_option("-o,--output", args->output, "Report file (default CLAIMS.md)");
  command->add_flag("--no-plots", args->no_plots, "Do not write the SVG plots");
  command->callback([args] { run_report(*args); });
}

const CommandRegistration kRegistration("proofline", 60, add_report);

}  // namespace
}  // namespace proofline::cli
