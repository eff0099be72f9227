// proofline diff: what changed between two versions of a claim (rule, agents,
// params), or between two ledger states given by their sizes (statuses, verdicts).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "src/claims/claim_registry.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/error.h"
#include "src/common/terminal_text.h"
#include "src/ledger/ledger.h"
#include "src/ledger/status_error.h"
#include "src/report/diff.h"
#include "src/report/synthesis_input.h"

namespace proofline::cli {
namespace {

using nlohmann::json;

struct DiffArgs {
  std::string ledger;
  bool json = false;
  // claim
  std::string id;
  int from_version = 0;  // 0: the version before to_version
  int to_version = 0;    // 0: the latest
  // ledger
  std::string from_state;
  std::string to_state;     // empty: the ledger now
  bool unverified = false;  // read entries whose leaf hash does not check out
  std::string key;          // --key VKEY
};

std::string value_text(const json& value) { return value.is_null() ? "—" : value.dump(); }

void run_claim_diff(const DiffArgs& args) {
  auto ledger = open_verified(ledger_path(args.ledger), args.unverified, nullptr, args.key);
  const std::optional<claims::RegisteredClaim> claim = claims::ClaimRegistry(*ledger).find(args.id);
  if (!claim) throw InputError("diff claim: no claim \"" + args.id + "\" is registered");
  const int latest = claim->latest().version;
  const int to = args.to_version ? args.to_version : latest;
  const int from = args.from_version ? args.from_version : to - 1;
  auto version = [&](int number, const char* option) -> const claims::RegisteredVersion& {
    for (const auto& v : claim->versions) {
      if (v.version == number) return v;
    }
    throw InputError("diff claim " + args.id + ": " + option + ": expected a version from 1 to " +
                     std::to_string(latest) + ", found " + std::to_string(number));
  };
  const auto& before = version(from, "--from");
  const auto& after = version(to, "--to");
  const std::vector<report::DocumentChange> changes =
      report::diff_documents(before.document, after.document);
  if (args.json) {
    json out = {{"claim", args.id},
                {"from", from},
                {"to", to},
                {"reason", after.reason},
                {"changes", json::array()}};
    for (const auto& change : changes) out["changes"].push_back(report::to_json(change));
    std::cout << json_text(out) << "\n";
    return;
  }
  std::cout << args.id << ": version " << from << " -> " << to
            << (after.reason.empty() ? "" : " (reason: " + visible_text(after.reason) + ")")
            << "\n";
  if (changes.empty()) std::cout << "  no change\n";
  for (const auto& change : changes) {
    std::cout << "  " << change.section << " " << change.path << ": ";
    if (change.op == "add") {
      std::cout << "added " << value_text(change.to) << "\n";
    } else if (change.op == "remove") {
      std::cout << "removed " << value_text(change.from) << "\n";
    } else {
      std::cout << value_text(change.from) << " -> " << value_text(change.to) << "\n";
    }
  }
}

// A state is a ledger size for now; checkpoint files can be accepted here later.
std::uint64_t state_size(const std::string& text, const char* option, std::uint64_t size_now) {
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    value = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || text[0] == '-') {
    throw InputError(std::string("diff ledger: ") + option +
                     ": expected a ledger size (a number of entries), found '" + text + "'");
  }
  if (value > size_now) {
    throw InputError(std::string("diff ledger: ") + option + ": expected a size up to " +
                     std::to_string(size_now) + " (the ledger now), found " + text);
  }
  return value;
}

void run_ledger_diff(const DiffArgs& args) {
  auto ledger = open_verified(ledger_path(args.ledger), args.unverified, nullptr, args.key);
  ledger::TreeHead head;
  ledger::throw_unless_ok(ledger->current_head(&head));
  const std::uint64_t from = state_size(args.from_state, "--from", head.size);
  const std::uint64_t to =
      args.to_state.empty() ? head.size : state_size(args.to_state, "--to", head.size);
  const report::LedgerContents contents = report::read_ledger_contents(*ledger);
  const std::vector<report::StatusChange> changes =
      report::diff_statuses(report::prefix_of(contents, from), report::prefix_of(contents, to));
  if (args.json) {
    json out = {{"from", from}, {"to", to}, {"claims", json::array()}};
    for (const auto& change : changes) out["claims"].push_back(report::to_json(change));
    std::cout << json_text(out) << "\n";
    return;
  }
  std::cout << "ledger size " << from << " -> " << to << ": " << count_text(changes.size(), "claim")
            << " changed\n";
  for (const auto& change : changes) {
    std::cout << "  " << change.id << ": " << (change.from.empty() ? "(new)" : change.from);
    if (change.from_version) std::cout << " (version " << change.from_version << ")";
    std::cout << " -> " << change.to << " (version " << change.to_version << ")\n";
    for (const auto& job : change.jobs) {
      std::cout << "    " << job.job << ": " << (job.from.empty() ? "no verdict" : job.from)
                << " -> " << (job.to.empty() ? "no verdict" : job.to) << "\n";
    }
  }
}

void add_diff(CLI::App& app) {
  auto args = std::make_shared<DiffArgs>();
  CLI::App* command = add_command_group(
      app, "diff", "What changed: between two versions of a claim, or two ledger states");

  CLI::App* claim = command->add_subcommand(
      "claim", "Rule, agents and params between two registered versions of a claim");
  claim->add_option("ID", args->id, "Claim id")->required();
  claim->add_option("--from", args->from_version, "Version (default: the one before --to)")
      ->check(CLI::PositiveNumber);
  claim->add_option("--to", args->to_version, "Version (default: the latest)")
      ->check(CLI::PositiveNumber);
  add_ledger_option(*claim, &args->ledger);
  claim->add_flag("--json", args->json, "Machine-readable output");
  add_reader_options(*claim, &args->unverified, &args->key);
  set_run(*claim, [args] {
    run_claim_diff(*args);
    return 0;
  });

  CLI::App* states = command->add_subcommand(
      "ledger", "Claim statuses and job verdicts that changed between two ledger sizes");
  states->add_option("--from", args->from_state, "Ledger size (entries) of the earlier state")
      ->required();
  states->add_option("--to", args->to_state, "Ledger size of the later state (default: now)");
  add_ledger_option(*states, &args->ledger);
  states->add_flag("--json", args->json, "Machine-readable output");
  add_reader_options(*states, &args->unverified, &args->key);
  set_run(*states, [args] {
    run_ledger_diff(*args);
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 55, add_diff);

}  // namespace
}  // namespace proofline::cli
