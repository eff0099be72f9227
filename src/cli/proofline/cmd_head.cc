// proofline head: the Merkle tree head (size and root) of the ledger now.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/error.h"
#include "src/ledger/ledger.h"
#include "src/ledger/status_error.h"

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
  set_run(*cmd, [args] {
    const std::string path = ledger_path(args->ledger);
    ledger::Options options = reader_options();
    options.read_only = !args->publish;
    // A published head is an append: it is signed like every other.
    std::unique_ptr<ledger::Ledger> ledger =
        args->publish ? open_for_append(path, args->key, options) : open_existing(path, options);
    ledger::TreeHead head;
    ledger::throw_unless_ok(args->publish ? ledger->publish_head(&head)
                                          : ledger->current_head(&head));
    if (args->json) {
      const nlohmann::json document = {
          {"size", head.size}, {"root", to_hex(head.root)}, {"time", head.time}};
      std::cout << document.dump(2) << "\n";
    } else {
      std::cout << head.size << ":" << to_hex(head.root) << "\n";
    }
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 80, add_head);

}  // namespace
}  // namespace proofline::cli
