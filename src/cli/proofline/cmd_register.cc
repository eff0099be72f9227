// proofline register FILE...: freeze claims and their rules in the ledger.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "src/claims/claim_registry.h"
#include "src/claims/model_check.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/common/input_error.h"
#include "src/ledger/ledger.h"

namespace proofline::cli {
namespace {

struct RegisterArgs {
  std::vector<std::string> files;
  std::string ledger;
  std::string key;
  bool json = false;
};

void run_register(const RegisterArgs& args) {
  // Every file is validated before the ledger is opened: one bad file leaves it untouched.
  std::vector<claims::Claim> claims;
  for (const std::string& file : args.files) claims.push_back(claims::load_claim_file(file));
  for (const claims::Claim& claim : claims) {
    claims::require_runnable(claim);
    claims::require_models_fit(claim);
  }

  std::unique_ptr<ledger::Ledger> ledger =
      open_for_append(ledger::resolve_ledger_path(args.ledger), args.key, ledger::Options{});
  const std::vector<claims::RegisterResult> results =
      claims::ClaimRegistry(*ledger).register_claims(claims);

  if (args.json) {
    nlohmann::json out = {{"claims", nlohmann::json::array()}};
    for (const auto& result : results) {
      out["claims"].push_back({{"id", result.id},
                               {"outcome", claims::to_string(result.outcome)},
                               {"version", result.version},
                               {"hash", result.hash},
                               {"seq", result.seq ? nlohmann::json(*result.seq) : nullptr},
                               {"file", result.source_path}});
    }
    std::cout << out.dump(2) << "\n";
    return;
  }
  for (const auto& result : results) {
    std::cout << result.id << ": " << claims::to_string(result.outcome) << ", version "
              << result.version << ", sha256 " << result.hash;
    if (result.seq) std::cout << ", ledger entry " << *result.seq;
    std::cout << " (" << result.source_path << ")\n";
  }
}

void add_register(CLI::App& app) {
  auto args = std::make_shared<RegisterArgs>();
  CLI::App* command = app.add_subcommand(
      "register",
      "Freeze claim files and their decision rules in the ledger (a changed file is refused: "
      "use amend)");
  command->add_option("FILE", args->files, "Claim files (JSON, see claims/README.md)")->required();
  add_ledger_option(*command, &args->ledger);
  add_signing_key_option(*command, &args->key);
  command->add_flag("--json", args->json, "Machine-readable output");
  command->callback([args] { run_register(*args); });
}

const CommandRegistration kRegistration("proofline", 10, add_register);

}  // namespace
}  // namespace proofline::cli
