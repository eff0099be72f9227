// proofline witness cosign: cosign a log's checkpoint only if consistent with the
// last one this witness cosigned (src/ledger/witness.h).
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <memory>

#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/common/atomic_file.h"
#include "src/ledger/small_file.h"
#include "src/ledger/status_error.h"
#include "src/ledger/witness.h"

namespace proofline::cli {
namespace {

struct WitnessArgs {
  std::string checkpoint;
  std::string log_key;
  std::string key;
  std::string state;
  std::string proof;
  std::string out;
};

void run_cosign(const WitnessArgs& args) {
  ledger::witness::Request request;
  request.checkpoint_path = args.checkpoint;
  ledger::Status status = ledger::read_small_file(args.checkpoint, ledger::kMaxCheckpointFileBytes,
                                                  "a signed checkpoint", &request.checkpoint_note);
  if (status.ok()) status = ledger::note::read_verifier_file(args.log_key, &request.log_key);
  if (status.ok()) status = ledger::note::read_signer_file(args.key, &request.witness_key);
  if (status.ok() && !args.proof.empty()) {
    std::string text;
    std::vector<ledger::Hash> proof;
    status = ledger::read_small_file(args.proof, ledger::kMaxSmallFileBytes, "a consistency proof",
                                     &text);
    if (status.ok()) status = ledger::parse_proof(text, args.proof, &proof);
    request.proof = proof;
  }
  ledger::throw_unless_ok(status);
  request.state_dir = args.state;
  request.timestamp =
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::seconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count());
  std::string cosigned;
  status = ledger::witness::cosign(request, &cosigned);
  // A refusal is a negative result (Corruption, exit 1); an unreadable state is
  // bad input or the system's failure; nothing is written either way.
  if (!status.ok()) ledger::throw_error(status, "witness: ");
  write_file_atomically(args.out, cosigned);
  std::cout << args.out << ": cosigned by " << request.witness_key.name << "\n";
}

void add_witness(CLI::App& app) {
  auto args = std::make_shared<WitnessArgs>();
  CLI::App* command = add_command_group(app, "witness", "A witness of a log's checkpoints");
  CLI::App* cosign = command->add_subcommand(
      "cosign",
      "Cosign CHECKPOINT if it is the first of its origin, or --proof shows it consistent with "
      "the last one cosigned (exit 1 and nothing written otherwise)");
  cosign->add_option("CHECKPOINT", args->checkpoint, "The log's signed checkpoint")->required();
  cosign->add_option("--log-key", args->log_key, "The log's verifier key")->required();
  cosign->add_option("--key", args->key, "The witness's signing key")->required();
  cosign->add_option("--state", args->state, "The witness's state directory")->required();
  cosign->add_option("--proof", args->proof,
                     "Consistency proof from the last cosigned checkpoint (proofline prove "
                     "consistency)");
  cosign->add_option("--out", args->out, "The cosigned checkpoint")->required();
  set_run(*cosign, [args] {
    run_cosign(*args);
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 88, add_witness);

}  // namespace
}  // namespace proofline::cli
