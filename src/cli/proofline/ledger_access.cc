#include "src/cli/proofline/ledger_access.h"

#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <vector>

#include "src/cli/proofline/ledger_location.h"
#include "src/common/error.h"
#include "src/ledger/signer_state.h"
#include "src/ledger/signing.h"
#include "src/ledger/status_error.h"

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
  const ledger::Status status = ledger::open_signed(ledger_path, key_path(ledger_path, key_flag),
                                                    options, &ledger, &generated);
  ledger::throw_unless_ok(status);
  if (!generated.empty()) {
    std::cerr << "proofline: new signing key " << generated << " (verifier key " << ledger_path
              << ".vkey): publish the .vkey, keep the .key secret\n";
  }
  return ledger;
}

ledger::Options reader_options(bool unverified) {
  ledger::Options options;
  options.read_only = true;
  options.create_if_missing = false;
  options.check_leaves = !unverified;
  return options;
}

std::unique_ptr<ledger::Ledger> open_existing(const std::string& ledger_path,
                                              const ledger::Options& options) {
  std::unique_ptr<ledger::Ledger> ledger;
  ledger::throw_unless_ok(ledger::Ledger::open(ledger_path, options, &ledger));
  return ledger;
}

void add_unverified_option(CLI::App& command, bool* unverified) {
  command.add_flag("--unverified", *unverified,
                   "Read the ledger even if its latest signed checkpoint, the signer's record of "
                   "it or an entry's leaf hash does not check out");
}

void add_reader_options(CLI::App& command, bool* unverified, std::string* vkey) {
  add_unverified_option(command, unverified);
  command.add_option("--key", *vkey, "The log's verifier key (default: LEDGER.vkey)");
}

namespace {

// The signer's records a reader can check: beside the signing key the writers
// use ($PROOFLINE_KEY, else LEDGER.key), and beside NAME.key for `--key NAME.vkey`.
std::vector<std::string> signer_state_paths(const std::string& ledger_path,
                                            const std::string& vkey) {
  std::vector<std::string> paths = {ledger::signer_state_path(key_path(ledger_path, ""))};
  const std::string suffix = ".vkey";
  if (vkey.size() > suffix.size() &&
      vkey.compare(vkey.size() - suffix.size(), suffix.size(), suffix) == 0) {
    const std::string sibling =
        ledger::signer_state_path(vkey.substr(0, vkey.size() - suffix.size()) + ".key");
    if (sibling != paths.front()) paths.push_back(sibling);
  }
  return paths;
}

}  // namespace

ledger::Status check_signer_records(ledger::Ledger& ledger, const std::string& vkey,
                                    const ledger::note::Verifier& key,
                                    std::optional<std::uint64_t> latest_size) {
  for (const std::string& state : signer_state_paths(ledger.path(), vkey)) {
    ledger::Status status = ledger::check_signer_state(ledger, state, key, latest_size);
    // A record this user may not read, or another key's, cannot be checked here
    // (its writer's appends refuse it).
    if (!status.ok() && !status.is_io_error() && !status.is_invalid_argument()) return status;
  }
  return ledger::Status::success();
}

std::unique_ptr<ledger::Ledger> open_verified(const std::string& ledger_path, bool unverified,
                                              std::string* checkpoint_note,
                                              const std::string& vkey) {
  ledger::Options options = reader_options(unverified);
  std::shared_ptr<const ledger::note::Verifier> key;
  const ledger::Status key_status =
      ledger::resolve_verifier(ledger_path, vkey, key_path(ledger_path, ""), &key);
  if (!key_status.ok() && !key_status.is_not_found()) ledger::throw_error(key_status);
  options.verifier = key;
  std::unique_ptr<ledger::Ledger> ledger = open_existing(ledger_path, options);
  ledger::StoredCheckpoint latest;
  ledger::Status status = key ? ledger->check_latest_checkpoint(&latest) : key_status;
  if (checkpoint_note != nullptr) *checkpoint_note = status.ok() ? latest.note : "";
  if (status.ok() && key) {
    status = check_signer_records(
        *ledger, vkey, *key,
        latest.note.empty() ? std::nullopt : std::optional<std::uint64_t>(latest.size));
  }
  if (!status.ok() && !unverified) {
    throw Error(kExitNegative,
                status.message() + " (run proofline verify; --unverified reads it anyway)");
  }
  return ledger;
}

ledger::SignedCheckpoint checked_checkpoint(ledger::Ledger& ledger, const std::string& file,
                                            const ledger::note::Verifier* key) {
  ledger::SignedCheckpoint checkpoint;
  ledger::throw_unless_ok(ledger::read_checkpoint_file(file, &checkpoint));
  ledger::Status status;
  if (key != nullptr) {
    status = ledger::check_log_signature(checkpoint, *key, file);
    if (!status.ok()) ledger::throw_error(ledger::Status::corruption(status.message()));
  }
  ledger::TreeHead head;
  status = ledger.head_at(checkpoint.body.size, &head);
  if (!status.ok()) {
    ledger::throw_error(
        ledger::Status::corruption(status.message() + ": cannot prove anything about " + file));
  }
  if (head.root != checkpoint.body.root) {
    ledger::throw_error(ledger::Status::corruption(
        ledger.path() + ": holds a different history: its tree at size " +
        std::to_string(head.size) + " has root " + to_hex(head.root) + ", " + file + " says " +
        to_hex(checkpoint.body.root)));
  }
  return checkpoint;
}

}  // namespace proofline::cli
