#include "src/cli/proofline/ledger_access.h"

#include <CLI/CLI.hpp>
#include <iostream>

#include "ledger/signing.h"
#include "src/cli/command_registry.h"
#include "src/common/input_error.h"

namespace proofline::cli {

void add_signing_key_option(CLI::App& command, std::string* key) {
  command.add_option("--key", *key,
                     "Signing key of the ledger (default: $PROOFLINE_KEY, else LEDGER.key; a new "
                     "ledger gets one)");
}

std::unique_ptr<ledger::Ledger> open_for_append(const std::string& ledger_path,
                                                const std::string& key_flag,
                                                ledger::Options options) {
  std::unique_ptr<ledger::Ledger> ledger;
  std::string generated;
  const ledger::Status status =
      ledger::open_signed(ledger_path, key_flag, options, &ledger, &generated);
  if (!status.ok()) throw InputError(status.message());
  if (!generated.empty()) {
    std::cerr << "proofline: new signing key " << generated << " (verifier key " << ledger_path
              << ".vkey): publish the .vkey, keep the .key secret\n";
  }
  return ledger;
}

void fail(const ledger::Status& status, const std::string& prefix) {
  if (!status.IsCorruption()) throw InputError(status.message());
  std::cerr << "proofline: " << prefix << status.message() << "\n";
  throw Exit{kExitNegative};
}

void add_unverified_option(CLI::App& command, bool* unverified) {
  command.add_flag("--unverified", *unverified,
                   "Read the ledger even if its latest signed checkpoint does not check out");
}

std::unique_ptr<ledger::Ledger> open_verified(const std::string& ledger_path, bool unverified,
                                              std::string* checkpoint_note) {
  ledger::Options options;
  options.read_only = true;
  options.create_if_missing = false;
  std::shared_ptr<const ledger::note::Verifier> key;
  ledger::Status key_status = ledger::resolve_verifier(ledger_path, "", &key);
  if (!key_status.ok() && !key_status.IsNotFound()) throw InputError(key_status.message());
  options.verifier = key;
  std::unique_ptr<ledger::Ledger> ledger;
  ledger::Status status = ledger::Ledger::Open(ledger_path, options, &ledger);
  if (!status.ok()) throw InputError(status.message());
  ledger::StoredCheckpoint latest;
  status = key ? ledger->CheckLatestCheckpoint(&latest) : key_status;
  if (checkpoint_note != nullptr) *checkpoint_note = status.ok() ? latest.note : "";
  if (!status.ok() && !unverified) {
    std::cerr << "proofline: " << status.message()
              << " (run proofline verify; --unverified reads it anyway)\n";
    throw Exit{kExitNegative};
  }
  return ledger;
}

}  // namespace proofline::cli
