// proofline checkpoint: sign the ledger's current tree head as a C2SP checkpoint.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/atomic_file.h"
#include "src/common/input_error.h"

namespace proofline::cli {
namespace {

struct CheckpointArgs {
  std::string ledger;
  std::string key;
  std::string out;
};

void add_checkpoint(CLI::App& app) {
  auto args = std::make_shared<CheckpointArgs>();
  CLI::App* command = app.add_subcommand(
      "checkpoint",
      "Sign the current tree head as a C2SP tlog-checkpoint, store it in the ledger and print it "
      "(exit 1 if entries no checkpoint covers are found)");
  add_ledger_option(*command, &args->ledger);
  add_signing_key_option(*command, &args->key);
  command->add_option("--out", args->out, "Also write the checkpoint to this file");
  command->callback([args] {
    ledger::Options options;
    options.create_if_missing = false;
    auto ledger = open_for_append(ledger_path(args->ledger), args->key, options);
    ledger::StoredCheckpoint checkpoint;
    const ledger::Status status = ledger->SignCheckpoint(&checkpoint);
    if (!status.ok()) fail(status);
    if (!args->out.empty()) write_file_atomically(args->out, checkpoint.note);
    std::cout << checkpoint.note;
  });
}

const CommandRegistration kRegistration("proofline", 82, add_checkpoint);

}  // namespace
}  // namespace proofline::cli
