// proofline keygen NAME --out PREFIX: an Ed25519 signed-note key pair.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/common/error.h"
#include "src/ledger/note.h"
#include "src/ledger/signing.h"
#include "src/ledger/status_error.h"

namespace proofline::cli {
namespace {

struct KeygenArgs {
  std::string name;
  std::string prefix;
};

void add_keygen(CLI::App& app) {
  auto args = std::make_shared<KeygenArgs>();
  CLI::App* command = app.add_subcommand(
      "keygen",
      "Write PREFIX.key (PRIVATE+KEY+NAME+HASH+BASE64, mode 0600) and PREFIX.vkey "
      "(NAME+HASH+BASE64): an Ed25519 key in the C2SP signed-note format");
  command->add_option("NAME", args->name, "Key name, e.g. example.com/mylog (no spaces, no '+')")
      ->required();
  command->add_option("--out", args->prefix, "Prefix of the two key files")->required();
  set_run(*command, [args] {
    ledger::note::Signer signer;
    ledger::Status status = ledger::note::generate_signer(args->name, &signer);
    if (status.ok()) status = ledger::write_key_files(signer, args->prefix);
    // An existing key at the prefix is the user's to move: never overwritten.
    if (status.is_conflict()) throw InputError(status.message());
    ledger::throw_unless_ok(status);
    std::cout << signer.verifier().text() << "\n";
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 85, add_keygen);

}  // namespace
}  // namespace proofline::cli
