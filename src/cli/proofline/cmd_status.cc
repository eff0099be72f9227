// proofline status: per claim its status, rebuild agreement, refutations and staleness.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/command_registry.h"
#include "common/input_error.h"
#include "ledger/ledger.h"
#include "ledger_access.h"
#include "orchestrator/claim_registry.h"
#include "report/ledger_status.h"
#include "report/synthesis.h"

namespace proofline::cli {
namespace {

struct StatusArgs {
  std::string ledger;
  bool json = false;
  bool unverified = false;
};

void print_text(const std::vector<report::ClaimStatus>& statuses) {
  if (statuses.empty()) std::cout << "no claims registered\n";
  for (const report::ClaimStatus& status : statuses) {
    std::cout << status.id << ": " << status.status << " (version " << status.version
              << "); rebuilds "
              << (status.rebuilds.verdict.empty() ? std::string("-") : status.rebuilds.verdict)
              << " " << status.rebuilds.agree << "/" << status.rebuilds.total << "; skeptics "
              << status.skeptics.refuted << "/" << status.skeptics.total << " refute"
              << (status.stale ? "; STALE" : "") << "\n";
    for (const std::string& reason : status.reasons) std::cout << "  why: " << reason << "\n";
    for (const std::string& id : status.unknown_ancestors) {
      std::cout << "  depends on " << id << ", which is not registered\n";
    }
    for (const std::string& id : status.failing_ancestors) {
      std::cout << "  depends on " << id << ", which does not hold\n";
    }
    for (const std::string& reason : status.stale_reasons) {
      std::cout << "  stale: " << reason << "\n";
    }
  }
}

void run_status(const StatusArgs& args) {
  std::unique_ptr<ledger::Ledger> ledger =
      open_verified(ledger::resolve_ledger_path(args.ledger), args.unverified);
  const std::vector<report::ClaimStatus> statuses =
      report::current_statuses(*ledger, orchestrator::PlanOptions{});
  if (!args.json) {
    print_text(statuses);
    return;
  }
  nlohmann::json out = {{"claims", nlohmann::json::array()}};
  for (const report::ClaimStatus& status : statuses) {
    out["claims"].push_back(report::status_json(status));
  }
  std::cout << out.dump(2) << "\n";
}

void add_status(CLI::App& app) {
  auto args = std::make_shared<StatusArgs>();
  CLI::App* command = app.add_subcommand(
      "status", "Per claim: status, rebuild agreement, skeptic refutations, staleness and why");
  add_ledger_option(*command, &args->ledger);
  add_unverified_option(*command, &args->unverified);
  command->add_flag("--json", args->json, "Machine-readable output");
  command->callback([args] { run_status(*args); });
}

const CommandRegistration kRegistration("proofline", 40, add_status);

}  // namespace
}  // namespace proofline::cli
