// proofline status: per claim its status, rebuild agreement, refutations and staleness.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <set>

#include "src/claims/claim_registry.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/common/atomic_file.h"
#include "src/common/input_error.h"
#include "src/ledger/ledger.h"
#include "src/report/gating.h"
#include "src/report/synthesis.h"
#include "src/report/synthesis_input.h"

namespace proofline::cli {
namespace {

struct StatusArgs {
  std::string ledger;
  bool json = false;
  bool unverified = false;
  std::string key;                   // --key VKEY
  std::vector<std::string> fail_on;  // gate states (report/gating.h)
  std::string junit;                 // JUnit XML file, if asked
};

void print_text(const std::vector<report::ClaimStatus>& statuses) {
  if (statuses.empty()) std::cout << "no claims registered\n";
  for (const report::ClaimStatus& status : statuses) {
    std::cout << status.id << ": " << status.status << " (version " << status.version
              << "); rebuilds "
              << (status.rebuilds.verdict_name().empty() ? std::string("-")
                                                         : status.rebuilds.verdict_name())
              << " " << status.rebuilds.agree << "/" << status.rebuilds.total << "; skeptics "
              << status.skeptics.refuted << "/" << status.skeptics.total << " refute"
              << (status.stale ? "; STALE" : "")
              << (status.stale_agent ? " (an agent moved or changed since registration)" : "")
              << "\n";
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

// --fail-on and --junit: exit 1 when a claim is in a gated state.
void apply_gate(const StatusArgs& args, const std::vector<report::ClaimStatus>& statuses) {
  const std::set<std::string> gate = report::parse_gate(args.fail_on);
  if (!args.junit.empty()) write_file_atomically(args.junit, report::junit_xml(statuses, gate));
  int failing = 0;
  for (const report::ClaimStatus& status : statuses) {
    if (!report::failed_states(status, gate).empty()) ++failing;
  }
  if (failing > 0) {
    std::cerr << "proofline status: " << failing << (failing == 1 ? " claim is" : " claims are")
              << " in a --fail-on state\n";
    throw Exit{1};
  }
}

void run_status(const StatusArgs& args) {
  report::parse_gate(args.fail_on);  // a bad --fail-on is exit 2 before any work
  std::unique_ptr<ledger::Ledger> ledger =
      open_verified(ledger::resolve_ledger_path(args.ledger), args.unverified, nullptr, args.key);
  const std::vector<report::ClaimStatus> statuses =
      report::current_statuses(*ledger, claims::PlanOptions{});
  if (!args.json) {
    print_text(statuses);
    apply_gate(args, statuses);
    return;
  }
  nlohmann::json out = {{"claims", nlohmann::json::array()}};
  for (const report::ClaimStatus& status : statuses) {
    out["claims"].push_back(report::status_json(status));
  }
  std::cout << json_text(out) << "\n";
  apply_gate(args, statuses);
}

void add_status(CLI::App& app) {
  auto args = std::make_shared<StatusArgs>();
  CLI::App* command = app.add_subcommand(
      "status", "Per claim: status, rebuild agreement, skeptic refutations, staleness and why");
  add_ledger_option(*command, &args->ledger);
  add_reader_options(*command, &args->unverified, &args->key);
  command->add_flag("--json", args->json, "Machine-readable output");
  command
      ->add_option("--fail-on", args->fail_on,
                   "Exit 1 when a claim is in one of these states: comma-separated BROKEN, "
                   "CONTESTED, INCOMPLETE, INCONCLUSIVE, CONFIRMED, STALE")
      ->delimiter(',');
  command->add_option("--junit", args->junit,
                      "Write JUnit XML: one testcase per claim, a failure for a --fail-on state");
  command->callback([args] { run_status(*args); });
}

const CommandRegistration kRegistration("proofline", 40, add_status);

}  // namespace
}  // namespace proofline::cli
