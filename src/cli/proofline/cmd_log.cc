// proofline log: the ledger's entries, oldest first, as text or as JSON.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/common/input_error.h"
#include "src/ledger/ledger.h"

namespace proofline::cli {
namespace {

struct LogArgs {
  std::string ledger;
  std::string claim;
  bool json = false;
};

nlohmann::json entry_json(const ledger::Entry& entry) {
  // A payload that is not JSON (a damaged ledger) is shown as the text it is.
  nlohmann::json payload = nlohmann::json::parse(entry.payload, nullptr, false);
  if (payload.is_discarded()) payload = entry.payload;
  return {{"seq", entry.seq},           {"kind", ledger::to_string(entry.kind)},
          {"claim_id", entry.claim_id}, {"time", entry.time},
          {"payload", payload},         {"leaf_hash", to_hex(entry.leaf_hash)}};
}

void add_log(CLI::App& app) {
  auto* cmd = app.add_subcommand("log", "List the ledger's entries, oldest first");
  auto args = std::make_shared<LogArgs>();
  add_ledger_option(*cmd, &args->ledger);
  cmd->add_option("--claim", args->claim, "Only the entries of this claim id");
  cmd->add_flag("--json", args->json,
                "Print a JSON array of {seq, kind, claim_id, time, payload, leaf_hash}");
  cmd->callback([args]() {
    const std::string path = ledger::resolve_ledger_path(args->ledger);
    std::unique_ptr<ledger::Ledger> ledger = open_existing(path);
    // Entries are streamed, so a long ledger is never held in memory whole.
    bool first = true;
    if (args->json) std::cout << "[";
    const ledger::Status status = ledger->ForEach(
        [&](const ledger::Entry& entry) {
          if (args->json) {
            std::cout << (first ? "\n  " : ",\n  ") << entry_json(entry).dump();
          } else {
            std::cout << entry.seq << "  " << entry.time << "  " << ledger::to_string(entry.kind)
                      << "  " << (entry.claim_id.empty() ? "-" : entry.claim_id) << "  "
                      << entry.payload << "\n";
          }
          first = false;
          return true;
        },
        args->claim.empty() ? std::nullopt : std::optional<std::string>(args->claim));
    if (args->json) std::cout << (first ? "]\n" : "\n]\n");
    std::cout.flush();
    fail_unless_ok(status);
  });
}

const CommandRegistration kRegistration("proofline", 90, add_log);

}  // namespace
}  // namespace proofline::cli
