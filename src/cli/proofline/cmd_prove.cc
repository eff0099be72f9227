// proofline prove inclusion|consistency: RFC 9162 proofs against signed checkpoints,
// printed as base64 hashes, one per line (§2.1.3.1 and §2.1.4.1 order).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/atomic_file.h"
#include "src/common/error.h"
#include "src/ledger/checkpoint.h"
#include "src/ledger/ledger.h"
#include "src/ledger/merkle.h"
#include "src/ledger/signing.h"
#include "src/ledger/status_error.h"

namespace proofline::cli {
namespace {

struct ProveArgs {
  std::string ledger;
  std::string key;
  std::uint64_t entry = 0;
  std::string checkpoint;
  std::string entry_out;
  std::string from;
  std::string to;
};

[[noreturn]] void cannot_prove(const std::string& message) {
  ledger::throw_error(ledger::Status::corruption(message));
}

std::unique_ptr<ledger::Ledger> open_reader(const ProveArgs& args,
                                            std::shared_ptr<const ledger::note::Verifier>* key) {
  const std::string path = ledger_path(args.ledger);
  const ledger::Status key_status =
      ledger::resolve_verifier(path, args.key, key_path(path, ""), key);
  if (!key_status.ok() && !key_status.is_not_found()) ledger::throw_error(key_status);
  return open_existing(path);
}

void run_inclusion(const ProveArgs& args) {
  std::shared_ptr<const ledger::note::Verifier> key;
  auto ledger = open_reader(args, &key);
  const ledger::SignedCheckpoint checkpoint =
      checked_checkpoint(*ledger, args.checkpoint, key.get());
  const std::uint64_t size = checkpoint.body.size;
  if (args.entry >= size) {
    cannot_prove("entry " + std::to_string(args.entry) + " is not in the tree of " +
                 std::to_string(size) + " entries that " + args.checkpoint + " signs");
  }
  std::vector<ledger::Hash> proof;
  ledger::Status status = ledger->inclusion_proof(args.entry, size, &proof);
  ledger::Entry entry;
  if (status.ok()) status = ledger->get(args.entry, &entry);
  if (!status.ok()) cannot_prove(status.message());
  const std::string leaf_bytes = ledger::entry_bytes(entry);
  if (!ledger::merkle::verify_inclusion(args.entry, size, ledger::merkle::leaf_hash(leaf_bytes),
                                        proof, checkpoint.body.root)) {
    cannot_prove(ledger->path() + ": entry " + std::to_string(args.entry) +
                 " does not hash into the signed tree (run proofline verify)");
  }
  if (!args.entry_out.empty()) write_file_atomically(args.entry_out, leaf_bytes);
  std::cout << ledger::format_proof(proof);
}

void run_consistency(const ProveArgs& args) {
  std::shared_ptr<const ledger::note::Verifier> key;
  auto ledger = open_reader(args, &key);
  const ledger::SignedCheckpoint old_checkpoint = checked_checkpoint(*ledger, args.from, key.get());
  const ledger::SignedCheckpoint new_checkpoint = checked_checkpoint(*ledger, args.to, key.get());
  if (old_checkpoint.body.origin != new_checkpoint.body.origin) {
    cannot_prove(args.from + " and " + args.to + " are checkpoints of different logs ('" +
                 old_checkpoint.body.origin + "', '" + new_checkpoint.body.origin + "')");
  }
  if (old_checkpoint.body.size > new_checkpoint.body.size) {
    cannot_prove(args.from + " (size " + std::to_string(old_checkpoint.body.size) +
                 ") is larger than " + args.to + " (size " +
                 std::to_string(new_checkpoint.body.size) + "): expected --from the older one");
  }
  std::vector<ledger::Hash> proof;
  const ledger::Status status =
      ledger->consistency_proof(old_checkpoint.body.size, new_checkpoint.body.size, &proof);
  if (!status.ok()) cannot_prove(status.message());
  if (!ledger::merkle::verify_consistency(old_checkpoint.body.size, new_checkpoint.body.size,
                                          old_checkpoint.body.root, new_checkpoint.body.root,
                                          proof)) {
    cannot_prove(ledger->path() +
                 ": the stored tree does not prove its own consistency (run "
                 "proofline verify)");
  }
  std::cout << ledger::format_proof(proof);
}

void add_prove(CLI::App& app) {
  auto args = std::make_shared<ProveArgs>();
  CLI::App* command = add_command_group(
      app, "prove", "RFC 9162 inclusion and consistency proofs against signed checkpoints");
  CLI::App* inclusion = command->add_subcommand(
      "inclusion",
      "The inclusion proof of an entry in the tree a checkpoint signs (exit 1 if "
      "this ledger cannot prove it)");
  inclusion->add_option("--entry", args->entry, "Entry (leaf index)")->required();
  inclusion->add_option("--checkpoint", args->checkpoint, "Checkpoint file")->required();
  inclusion->add_option("--entry-out", args->entry_out,
                        "Write the entry's leaf bytes (whose RFC 6962 leaf hash is in the tree)");
  CLI::App* consistency = command->add_subcommand(
      "consistency",
      "The consistency proof between two checkpoints (exit 1 if this ledger cannot prove it)");
  consistency->add_option("--from", args->from, "The older checkpoint file")->required();
  consistency->add_option("--to", args->to, "The newer checkpoint file")->required();
  for (CLI::App* sub : {inclusion, consistency}) {
    add_ledger_option(*sub, &args->ledger);
    sub->add_option("--key", args->key, "The log's verifier key (default: LEDGER.vkey)");
  }
  set_run(*inclusion, [args] {
    run_inclusion(*args);
    return 0;
  });
  set_run(*consistency, [args] {
    run_consistency(*args);
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 86, add_prove);

}  // namespace
}  // namespace proofline::cli
