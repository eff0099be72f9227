// proofline verify: recompute the ledger and compare it with every hash and head
// it records, and optionally with a head the caller kept from earlier.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/error.h"
#include "src/ledger/checkpoint.h"
#include "src/ledger/ledger.h"
#include "src/ledger/signing.h"
#include "src/ledger/status_error.h"

namespace proofline::cli {
namespace {

// "SIZE:ROOT" as `proofline head` prints it.
ledger::TreeHead parse_head_option(const std::string& text) {
  const std::string expected =
      "--head: expected SIZE:ROOT (an entry count, ':', 64 hexadecimal digits), found '" + text +
      "'";
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon > 19) throw InputError(expected);
  ledger::TreeHead head;
  for (std::size_t i = 0; i < colon; ++i) {
    if (text[i] < '0' || text[i] > '9') throw InputError(expected);
  }
  head.size = std::stoull(text.substr(0, colon));
  if (!from_hex(std::string_view(text).substr(colon + 1), &head.root)) throw InputError(expected);
  return head;
}

struct VerifyArgs {
  std::string ledger;
  std::string head;
  std::string checkpoint;
  std::string key;
  std::vector<std::string> witnesses;
  bool json = false;
  bool all_signatures = false;
};

// Prints the outcome (text or JSON); the exit status, 1 for a negative one.
int finish(const VerifyArgs& args, const std::string& path, const ledger::VerifyReport& report,
           const ledger::Status& status, const std::optional<ledger::TreeHead>& expected) {
  if (args.json) {
    nlohmann::json out = {{"ledger", path},
                          {"intact", status.ok()},
                          {"entries_checked", report.entries_checked},
                          {"heads_checked", report.heads_checked},
                          {"checkpoints_checked", report.checkpoints_checked},
                          {"signatures_checked", report.signatures_checked},
                          {"signatures_verified", report.signatures_verified},
                          {"covered", report.covered}};
    if (status.ok()) {
      out["head"] = {{"size", report.head.size}, {"root", to_hex(report.head.root)}};
    } else {
      out["error"] = status.message();
      out["bad_entry"] = status.bad_seq() ? nlohmann::json(*status.bad_seq()) : nullptr;
    }
    if (expected) out["checkpoint"] = {{"size", expected->size}, {"root", to_hex(expected->root)}};
    std::cout << out.dump(2) << "\n";
    return status.ok() ? 0 : kExitNegative;
  }
  if (!status.ok()) {
    std::cerr << "proofline: " << status.message() << "\n";
    return kExitNegative;
  }
  std::cout << path << ": intact: " << report.entries_checked << " entries, "
            << report.heads_checked << " recorded heads checked; head " << report.head.size << ":"
            << to_hex(report.head.root);
  if (report.checkpoints_checked > 0) {
    std::cout << "; " << report.checkpoints_checked << " signed checkpoints"
              << (report.signatures_checked
                      ? " (" + std::to_string(report.signatures_verified) + " signatures checked)"
                      : " (signatures NOT checked: no verifier key)")
              << ", every entry covered";
  }
  if (expected) {
    std::cout << "; append-only extension of "
              << (args.checkpoint.empty() ? "the given head " : "the checkpoint ") << expected->size
              << ":" << to_hex(expected->root);
  }
  std::cout << "\n";
  return 0;
}

int run_verify(const VerifyArgs& args) {
  std::optional<ledger::TreeHead> expected;
  if (!args.head.empty()) expected = parse_head_option(args.head);
  const std::string path = ledger_path(args.ledger);
  ledger::Options options = reader_options();
  std::shared_ptr<const ledger::note::Verifier> key;
  ledger::Status key_status = ledger::resolve_verifier(path, args.key, key_path(path, ""), &key);
  if (!key_status.ok() && !(key_status.is_not_found() && args.checkpoint.empty())) {
    ledger::throw_error(
        key_status.is_not_found()
            ? ledger::Status::not_found(key_status.message() +
                                        " (--checkpoint needs the log's --key VKEY)")
            : key_status);
  }
  options.verifier = key;
  options.verify_all_signatures = args.all_signatures;
  ledger::VerifyReport report;
  if (!args.checkpoint.empty()) {
    if (expected) throw InputError("verify: expected --head or --checkpoint, not both");
    ledger::SignedCheckpoint checkpoint;
    ledger::Status status = ledger::read_checkpoint_file(args.checkpoint, &checkpoint);
    ledger::throw_unless_ok(status);
    status = ledger::check_log_signature(checkpoint, *key, args.checkpoint);
    for (const std::string& witness_path : args.witnesses) {
      if (!status.ok()) break;
      ledger::note::Verifier witness;
      const ledger::Status read = ledger::note::read_verifier_file(witness_path, &witness);
      ledger::throw_unless_ok(read);
      const ledger::note::Check check = ledger::note::check(checkpoint.note, witness);
      if (check != ledger::note::Check::kVerified) {
        status = ledger::Status::corruption(args.checkpoint + ": " +
                                            (check == ledger::note::Check::kNoSignature
                                                 ? "not cosigned by the witness "
                                                 : "a bad signature by the witness ") +
                                            witness.name + " (" + witness_path + ")");
      }
    }
    expected = ledger::TreeHead{checkpoint.body.size, checkpoint.body.root, ""};
    if (!status.ok()) return finish(args, path, report, status, expected);
  }
  std::unique_ptr<ledger::Ledger> ledger;
  ledger::Status status = ledger::Ledger::open(path, options, &ledger);
  if (!status.ok() && !status.is_corruption()) ledger::throw_error(status);
  if (status.ok()) {
    report = ledger->verify(expected);
    status = report.status;
  }
  // An intact ledger that lost what its signer last signed (truncated, an older
  // copy, checkpoints deleted) is still not the signed history.
  if (status.ok() && key) {
    status = check_signer_records(*ledger, args.key, *key,
                                  report.checkpoints_checked > 0
                                      ? std::optional<std::uint64_t>(report.covered)
                                      : std::nullopt);
  }
  if (!status.ok() && !status.is_corruption()) ledger::throw_error(status);
  return finish(args, path, report, status, expected);
}

void add_verify(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "verify",
      "Recompute every leaf hash, stored subtree hash and tree head of the ledger, and check "
      "every signed checkpoint's root against the tree; signatures are checked for the latest "
      "and the first checkpoint and 16 drawn at random each run (--all-signatures: every one) "
      "(exit 0 intact, 1 tampered, 2 unreadable)");
  auto args = std::make_shared<VerifyArgs>();
  add_ledger_option(*cmd, &args->ledger);
  cmd->add_option("--head", args->head,
                  "A head printed earlier by `proofline head` (SIZE:ROOT); the ledger must still "
                  "begin with exactly those entries");
  cmd->add_option("--checkpoint", args->checkpoint,
                  "A signed checkpoint published earlier: its signature must verify under --key "
                  "and the ledger must be an append-only extension of it");
  cmd->add_option("--key", args->key, "The log's verifier key (default: LEDGER.vkey)");
  cmd->add_option("--witness", args->witnesses,
                  "A witness's verifier key whose cosignature the checkpoint must carry");
  cmd->add_flag("--json", args->json, "Machine-readable outcome");
  cmd->add_flag("--all-signatures", args->all_signatures,
                "Check the signature of every stored checkpoint (about 50 us each), not only the "
                "latest's, the first's and a random sample's");
  set_run(*cmd, [args] { return run_verify(*args); });
}

const CommandRegistration kRegistration("proofline", 70, add_verify);

}  // namespace
}  // namespace proofline::cli
