// proofline head: the Merkle tree head (size and root) of the ledger now.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "ledger/ledger.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/common/input_error.h"

namespace proofline::cli {
namespace {

struct HeadArgs {
  std::string ledger;
  bool publish = false;
  bool json = false;
  std::string key;
};

void add_head(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "head", "Print the ledger's current tree head as SIZE:ROOT (the form verify --head takes)");
  auto args = std::make_shared<HeadArgs>();
  add_ledger_option(*cmd, &args->ledger);
  cmd->add_flag("--publish", args->publish,
                "Also store the head in the ledger and append a tree_head entry recording it");
  add_signing_key_option(*cmd, &args->key);
  cmd->add_flag("--json", args->json, "Print {\"size\", \"root\", \"time\"} as JSON");
  cmd->callback([args]() {
    const std::string path = ledger::resolve_ledger_path(args->ledger);
    ledger::Options options;
    options.read_only = !args->publish;
    options.create_if_missing = false;
    std::unique_ptr<ledger::Ledger> ledger;
    // A published head is an append: it is signed like every other.
    ledger::Status status = ledger::Status::OK();
    if (args->publish) {
      ledger = open_for_append(path, args->key, options);
    } else {
      status = ledger::Ledger::Open(path, options, &ledger);
    }
    ledger::TreeHead head;
    if (status.ok())
      status = args->publish ? ledger->PublishHead(&head) : ledger->CurrentHead(&head);
    if (!status.ok()) {
      if (!status.IsCorruption()) throw InputError(status.message());
      std::cerr << "proofline: " << status.message() << "\n";
      throw Exit{kExitNegative};
    }
    if (args->json) {
      const nlohmann::json document = {
          {"size", head.size}, {"root", to_hex(head.root)}, {"time", head.time}};
      std::cout << document.dump(2) << "\n";
    } else {
      std::cout << head.size << ":" << to_hex(head.root) << "\n";
    }
  });
}

const CommandRegistration kRegistration("proofline", 80, add_head);

}  // namespace
}  // namespace proofline::cli
