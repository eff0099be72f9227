// proofline checkpoint: sign the ledger's current tree head as a C2SP checkpoint.
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/atomic_file.h"
#include "src/common/error.h"
#include "src/ledger/signer_state.h"
#include "src/ledger/signing.h"
#include "src/ledger/status_error.h"

namespace proofline::cli {
namespace {

struct CheckpointArgs {
  std::string ledger;
  std::string key;
  std::string out;
  bool accept_rollback = false;
};

// --accept-rollback: the ledger must verify whole under the key (every entry
// rehashed, every checkpoint's signature); then what the signer's record has and
// the ledger no longer has is said on stderr before the record is replaced.
void explain_rollback(const std::string& ledger_path, const std::string& key_flag) {
  const std::string signing_key = key_path(ledger_path, key_flag);
  ledger::note::Signer signer;
  ledger::throw_unless_ok(ledger::note::read_signer_file(signing_key, &signer));
  const ledger::note::Verifier key = signer.verifier();
  std::optional<ledger::SignedCheckpoint> state;
  const std::string state_path = ledger::signer_state_path(signing_key);
  ledger::throw_unless_ok(ledger::read_signer_state(state_path, key, &state));
  struct stat info {};
  std::uint64_t size = 0;
  std::optional<std::uint64_t> latest;
  std::unique_ptr<ledger::Ledger> ledger;
  if (::stat(ledger_path.c_str(), &info) == 0) {
    ledger::Options options = reader_options();
    options.verifier = std::make_shared<ledger::note::Verifier>(key);
    ledger = open_existing(ledger_path, options);
    const ledger::VerifyReport report = ledger->verify();
    if (!report.status.ok()) {
      ledger::throw_error(report.status,
                          "not accepting a rollback to a ledger that does not verify: ");
    }
    size = report.entries_checked;
    std::vector<ledger::StoredCheckpoint> checkpoints;
    ledger::throw_unless_ok(ledger->stored_checkpoints(&checkpoints));
    if (!checkpoints.empty()) latest = checkpoints.back().size;
  }
  std::string given_up;
  if (!state) {
    given_up = "nothing (" + state_path + " records no checkpoint)";
  } else {
    given_up = ledger::disagreement_with_state(
        *state, state_path, size,
        [&](std::uint64_t at, ledger::Hash* root) {
          if (!ledger) return ledger::Status::not_found(ledger_path + ": no ledger");
          ledger::TreeHead head;
          ledger::Status read = ledger->head_at(at, &head);
          *root = head.root;
          return read;
        },
        latest);
    if (given_up.empty()) given_up = "nothing (the ledger extends " + state_path + ")";
  }
  std::cerr << "proofline: accepting a rollback of " << ledger_path << " (" << size
            << " entries); given up: " << given_up << "\n";
}

void add_checkpoint(CLI::App& app) {
  auto args = std::make_shared<CheckpointArgs>();
  CLI::App* command = app.add_subcommand(
      "checkpoint",
      "Sign the current tree head as a C2SP tlog-checkpoint, store it in the ledger and print it "
      "(exit 1 if entries no checkpoint covers are found)");
  add_ledger_option(*command, &args->ledger);
  add_signing_key_option(*command, &args->key);
  command->add_option("--out", args->out, "Also write the checkpoint to this file");
  command->add_flag("--accept-rollback", args->accept_rollback,
                    "The ledger was put back from a backup (or started again) on purpose: say "
                    "what the signer's record (KEY.state) has that the ledger no longer has, and "
                    "sign the ledger as it is if it verifies whole");
  set_run(*command, [args] {
    const std::string path = ledger_path(args->ledger);
    ledger::Options options;
    options.create_if_missing = args->accept_rollback;
    if (args->accept_rollback) {
      explain_rollback(path, args->key);
      options.accept_rollback = true;
    }
    auto ledger = open_for_append(path, args->key, options);
    ledger::StoredCheckpoint checkpoint;
    const ledger::Status status = ledger->sign_checkpoint(&checkpoint);
    if (!status.ok()) ledger::throw_error(status);
    if (!args->out.empty()) write_file_atomically(args->out, checkpoint.note);
    std::cout << checkpoint.note;
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 82, add_checkpoint);

}  // namespace
}  // namespace proofline::cli
