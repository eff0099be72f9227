// proofline amend FILE --reason TEXT: register a new version of a claim.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "src/claims/claim_registry.h"
#include "src/claims/model_check.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/error.h"
#include "src/ledger/ledger.h"

namespace proofline::cli {
namespace {

struct AmendArgs {
  std::string file;
  std::string reason;
  std::string ledger;
  std::string key;
  bool json = false;
};

void run_amend(const AmendArgs& args) {
  const claims::Claim claim = claims::load_claim_file(args.file);
  claims::require_runnable(claim);
  claims::require_models_fit(claim);
  ledger::Options options;
  options.create_if_missing = false;  // nothing can be amended in a ledger that does not exist
  const LedgerLocation location = locate_ledger(args.ledger);
  say_which_ledger(location);
  std::unique_ptr<ledger::Ledger> ledger = open_for_append(location.path, args.key, options);
  const claims::RegisterResult result =
      claims::ClaimRegistry(*ledger).amend_claim(claim, args.reason);

  if (args.json) {
    std::cout << nlohmann::json{{"id", result.id},
                                {"outcome", claims::to_string(result.outcome)},
                                {"version", result.version},
                                {"hash", result.hash},
                                {"seq", result.seq ? nlohmann::json(*result.seq) : nullptr},
                                {"reason", args.reason},
                                {"file", result.source_path}}
                     .dump(2)
              << "\n";
    return;
  }
  if (result.outcome == claims::RegisterOutcome::kUnchanged) {
    std::cout << result.id << ": unchanged, version " << result.version << ", sha256 "
              << result.hash << " (nothing to amend)\n";
    return;
  }
  std::cout << result.id << ": amended, version " << result.version << ", sha256 " << result.hash
            << ", ledger entry " << *result.seq << "; earlier versions and their verdicts stay "
            << "in the ledger\n";
}

void add_amend(CLI::App& app) {
  auto args = std::make_shared<AmendArgs>();
  CLI::App* command = app.add_subcommand(
      "amend", "Register a changed claim file as a new version, with the reason for the change");
  command->add_option("FILE", args->file, "The changed claim file")->required();
  command->add_option("--reason", args->reason, "Why the claim or its rule changed")->required();
  add_ledger_option(*command, &args->ledger);
  add_signing_key_option(*command, &args->key);
  command->add_flag("--json", args->json, "Machine-readable output");
  set_run(*command, [args] {
    run_amend(*args);
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 20, add_amend);

}  // namespace
}  // namespace proofline::cli
