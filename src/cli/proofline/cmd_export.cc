// proofline export tiles DIR --checkpoint FILE: the ledger as a C2SP tlog-tiles tree.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/error.h"
#include "src/ledger/checkpoint.h"
#include "src/ledger/signing.h"
#include "src/ledger/status_error.h"
#include "src/ledger/tiles.h"

namespace proofline::cli {
namespace {

struct ExportArgs {
  std::string ledger;
  std::string key;
  std::string directory;
  std::string checkpoint;
};

void run_export(const ExportArgs& args) {
  const std::string path = ledger_path(args.ledger);
  std::shared_ptr<const ledger::note::Verifier> key;
  ledger::throw_unless_ok(ledger::resolve_verifier(path, args.key, key_path(path, ""), &key));
  std::unique_ptr<ledger::Ledger> ledger = open_existing(path);
  const ledger::SignedCheckpoint checkpoint =
      checked_checkpoint(*ledger, args.checkpoint, key.get());
  ledger::tiles::ExportReport report;
  ledger::throw_unless_ok(
      ledger::tiles::export_tiles(*ledger, checkpoint, args.directory, &report));
  std::cout << args.directory << ": " << checkpoint.body.size << " entries in " << report.bundles
            << " entry bundles and " << report.tiles << " hash tiles (c2sp.org/tlog-tiles)\n";
}

void add_export(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* command = add_command_group(app, "export", "Export the ledger for static serving");
  CLI::App* tiles = command->add_subcommand(
      "tiles",
      "Write DIR/checkpoint, DIR/tile/L/N (height 8), DIR/tile/entries/N and DIR/payload/N for "
      "the tree a checkpoint signs");
  tiles->add_option("DIR", args->directory, "Output directory")->required();
  tiles->add_option("--checkpoint", args->checkpoint, "A checkpoint of this ledger")->required();
  tiles->add_option("--key", args->key, "The log's verifier key (default: LEDGER.vkey)");
  add_ledger_option(*tiles, &args->ledger);
  set_run(*tiles, [args] {
    run_export(*args);
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 87, add_export);

}  // namespace
}  // namespace proofline::cli
