// proofline show CLAIM: a claim's frozen rule, its versions and every verdict of its jobs.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "src/claims/claim_registry.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/error.h"
#include "src/common/nearest_word.h"
#include "src/common/terminal_text.h"
#include "src/ledger/ledger.h"
#include "src/report/explanation.h"
#include "src/report/synthesis.h"
#include "src/report/synthesis_input.h"

namespace proofline::cli {
namespace {

using nlohmann::json;

struct ShowArgs {
  std::string claim;
  std::string ledger;
  bool json = false;
  bool unverified = false;
  std::string key;  // --key VKEY
};

json version_json(const claims::RegisteredVersion& version) {
  return {{"version", version.version},
          {"hash", version.hash},
          {"time", version.time},
          {"seq", version.seq},
          {"source_path", version.source_path},
          {"reason", version.reason},
          {"previous_hash", version.previous_hash},
          {"agents", version.agents ? claims::identities_json(*version.agents) : json(nullptr)},
          {"rule", version.document.value("rule", json::object())},
          {"document", version.document}};
}

json verdict_json(const report::RecordedVerdict& verdict) {
  const claims::VerdictRecord& record = verdict.record;
  return {{"seq", verdict.seq},
          {"claim_version", record.claim_version},
          {"claim_hash", record.claim_hash},
          {"role", record.role},
          {"roster_index", record.roster_index},
          {"agent", record.agent},
          {"params", record.params},
          {"verdict", record.verdict},
          {"reason", record.reason},
          {"lets", record.lets},
          {"inputs_key", record.inputs_key},
          {"end_time", record.provenance.end_time}};
}

void print_text(const claims::RegisteredClaim& claim,
                const std::vector<report::RecordedVerdict>& verdicts,
                const report::ClaimStatus* status) {
  const claims::RegisteredVersion& latest = claim.latest();
  std::cout << claim.id << ": " << visible_text(latest.document.value("title", std::string()))
            << "\n"
            << "  " << visible_text(latest.document.value("statement", std::string())) << "\n";
  if (status) {
    std::cout << "status: " << status->status << " (version " << status->version << ")"
              << (status->stale_agent ? "; STALE: an agent moved or changed since registration"
                                      : "")
              << "\n";
    for (const claims::AgentCheck& agent : status->agents) {
      std::cout << "  agent " << agent.label << " " << visible_text(agent.agent) << ": "
                << (agent.stale() ? "STALE (" + std::string(claims::to_string(agent.state)) + ")"
                                  : std::string(claims::to_string(agent.state)))
                << ": " << visible_text(agent.comparison()) << "\n";
    }
    for (const std::string& line : report::margin_lines(claim, *status))
      std::cout << "  " << visible_text(line) << "\n";
  }
  for (auto it = claim.versions.rbegin(); it != claim.versions.rend(); ++it) {
    std::cout << "version " << it->version << (it->version == latest.version ? " (current)" : "")
              << ": sha256 " << it->hash << ", " << it->time << ", ledger entry " << it->seq
              << "\n";
    if (!it->reason.empty()) {
      std::cout << "  amended from " << it->previous_hash.substr(0, 12) << ": "
                << visible_text(it->reason) << "\n";
    }
    std::cout << "  file: " << visible_text(it->source_path) << "\n"
              << "  rule: " << it->document.value("rule", json::object()).dump() << "\n";
  }
  std::cout << "verdicts: " << verdicts.size() << "\n";
  for (const report::RecordedVerdict& verdict : verdicts) {
    const claims::VerdictRecord& record = verdict.record;
    std::cout << "  #" << verdict.seq << " v" << record.claim_version << " " << record.role << "["
              << record.roster_index << "] " << record.agent << " " << record.params.dump() << ": "
              << claims::to_string(record.verdict) << " (" << visible_text(record.reason) << ")\n";
  }
}

void run_show(const ShowArgs& args) {
  const std::string path = ledger_path(args.ledger);
  std::unique_ptr<ledger::Ledger> ledger = open_verified(path, args.unverified, nullptr, args.key);
  // Only the claim's entries and those its status depends on, through the claim
  // index: O(log n) each in a ledger of n entries.
  const report::LedgerContents contents = report::read_claim_contents(*ledger, args.claim);
  const claims::RegisteredClaim* claim = nullptr;
  for (const auto& candidate : contents.claims) {
    if (candidate.id == args.claim) claim = &candidate;
  }
  if (!claim) {
    // Not registered: the whole list of ids, for the nearest one.
    std::vector<std::string> ids;
    for (const auto& candidate : claims::ClaimRegistry(*ledger).all()) ids.push_back(candidate.id);
    throw InputError(path + ": expected a registered claim id, found \"" + args.claim + "\"" +
                     did_you_mean(args.claim, ids) + " (not registered; see `proofline status`)");
  }
  const std::vector<report::RecordedVerdict> verdicts = report::verdicts_of(contents, claim->id);
  const std::vector<report::ClaimStatus> statuses =
      report::synthesize(report::claim_inputs(contents, claims::PlanOptions{}), contents.verdicts);
  const report::ClaimStatus* status = nullptr;
  for (const auto& candidate : statuses) {
    if (candidate.id == claim->id) status = &candidate;
  }

  if (!args.json) {
    print_text(*claim, verdicts, status);
    return;
  }
  const claims::RegisteredVersion& latest = claim->latest();
  json out = {{"id", claim->id},
              {"title", latest.document.value("title", std::string())},
              {"statement", latest.document.value("statement", std::string())},
              {"version", latest.version},
              {"hash", latest.hash},
              {"time", latest.time},
              {"rule", latest.document.value("rule", json::object())},
              {"versions", json::array()},
              {"verdicts", json::array()},
              {"status", status ? report::status_json(*status) : json(nullptr)}};
  for (const auto& version : claim->versions) out["versions"].push_back(version_json(version));
  for (const auto& verdict : verdicts) out["verdicts"].push_back(verdict_json(verdict));
  std::cout << out.dump(2) << "\n";
}

void add_show(CLI::App& app) {
  auto args = std::make_shared<ShowArgs>();
  CLI::App* command = app.add_subcommand(
      "show", "A claim's frozen rule, hash, versions and amendments, and every verdict recorded");
  command->add_option("CLAIM", args->claim, "Claim id")->required();
  add_ledger_option(*command, &args->ledger);
  add_reader_options(*command, &args->unverified, &args->key);
  command->add_flag("--json", args->json, "Machine-readable output");
  set_run(*command, [args] {
    run_show(*args);
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 50, add_show);

}  // namespace
}  // namespace proofline::cli
