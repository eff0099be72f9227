// proofline verify: recompute the ledger and compare it with every hash and head
// it records, and optionally with a head the caller kept from earlier.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "cli/command_registry.h"
#include "common/input_error.h"
#include "ledger/ledger.h"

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

void add_verify(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "verify",
      "Recompute every leaf hash and stored tree head of the ledger (exit 0 intact, 1 tampered, "
      "2 unreadable)");
  auto ledger_flag = std::make_shared<std::string>();
  auto head_text = std::make_shared<std::string>();
  add_ledger_option(*cmd, ledger_flag.get());
  cmd->add_option("--head", *head_text,
                  "A head printed earlier by `proofline head` (SIZE:ROOT); the ledger must still "
                  "begin with exactly those entries");
  cmd->callback([ledger_flag, head_text]() {
    std::optional<ledger::TreeHead> expected;
    if (!head_text->empty()) expected = parse_head_option(*head_text);
    const std::string path = ledger::resolve_ledger_path(*ledger_flag);
    ledger::Options options;
    options.read_only = true;
    options.create_if_missing = false;
    std::unique_ptr<ledger::Ledger> ledger;
    ledger::Status status = ledger::Ledger::Open(path, options, &ledger);
    if (!status.ok() && !status.IsCorruption()) throw InputError(status.message());
    ledger::VerifyReport report;
    if (status.ok()) {
      report = ledger->Verify(expected);
      status = report.status;
    }
    if (!status.ok()) {
      if (!status.IsCorruption()) throw InputError(status.message());
      std::cerr << "proofline: " << status.message() << "\n";
      throw Exit{kExitNegative};
    }
    std::cout << path << ": intact: " << report.entries_checked << " entries, "
              << report.heads_checked << " recorded heads checked; head " << report.head.size << ":"
              << to_hex(report.head.root);
    if (expected) {
      std::cout << "; consistent with the given head " << expected->size << ":"
                << to_hex(expected->root);
    }
    std::cout << "\n";
  });
}

const CommandRegistration kRegistration("proofline", 70, add_verify);

}  // namespace
}  // namespace proofline::cli
