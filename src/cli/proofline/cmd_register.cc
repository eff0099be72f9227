// proofline register FILE...: freeze claims and their rules in the ledger.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "src/claims/claim_registry.h"
#include "src/claims/model_check.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/error.h"
#include "src/common/json_file.h"
#include "src/ledger/ledger.h"

namespace proofline::cli {
namespace {

struct RegisterArgs {
  std::vector<std::string> files;
  std::string ledger;
  std::string key;
  bool json = false;
  bool keep_going = false;
};

// The claim in `file`; a JSON object without "rule" is named as not a claim file at
// all (a stray package.json beside the claims), before any schema detail.
claims::Claim load_claim(const std::string& file) {
  const nlohmann::json document = read_json_file(file);
  if (document.is_object() && !document.contains("rule"))
    throw InputError(file + ": not a claim file (no \"rule\")");
  return claims::load_claim_file(file);
}

void run_register(const RegisterArgs& args) {
  // Every file is validated before the ledger is opened: one bad file leaves it
  // untouched, unless --keep-going registers the others (and still exits 2).
  std::vector<claims::Claim> claims;
  std::vector<std::string> refused;
  for (const std::string& file : args.files) {
    try {
      claims::Claim claim = load_claim(file);
      claims::require_runnable(claim);
      claims::require_models_fit(claim);
      claims.push_back(std::move(claim));
    } catch (const InputError& error) {
      if (!args.keep_going) throw;
      refused.push_back(error.what());
    }
  }
  for (const std::string& line : refused) std::cerr << "proofline register: " << line << "\n";
  if (claims.empty() && !refused.empty()) {
    throw InputError("register: no claim file to register (" + count_text(refused.size(), "file") +
                     " refused)");
  }

  const LedgerLocation location = locate_ledger(args.ledger);
  say_which_ledger(location);
  std::unique_ptr<ledger::Ledger> ledger =
      open_for_append(location.path, args.key, ledger::Options{});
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
    if (!refused.empty()) {
      throw InputError("register: " + count_text(refused.size(), "file") +
                       " refused, the others registered (--keep-going)");
    }
    return;
  }
  for (const auto& result : results) {
    std::cout << result.id << ": " << claims::to_string(result.outcome) << ", version "
              << result.version << ", sha256 " << result.hash;
    if (result.seq) std::cout << ", ledger entry " << *result.seq;
    std::cout << " (" << result.source_path << ")\n";
  }
  if (!refused.empty()) {
    throw InputError("register: " + count_text(refused.size(), "file") +
                     " refused, the others registered (--keep-going)");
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
  command->add_flag("-k,--keep-going", args->keep_going,
                    "Register the valid files even when others are refused (exit 2 still)");
  set_run(*command, [args] {
    run_register(*args);
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 10, add_register);

}  // namespace
}  // namespace proofline::cli
