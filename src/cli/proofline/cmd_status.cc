// proofline status: per claim its status, rebuild agreement, refutations and staleness.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "src/claims/claim_registry.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/common/atomic_file.h"
#include "src/common/error.h"
#include "src/common/parallel_for.h"
#include "src/common/terminal_text.h"
#include "src/common/utc_time.h"
#include "src/ledger/ledger.h"
#include "src/ledger/status_error.h"
#include "src/report/explanation.h"
#include "src/report/gating.h"
#include "src/report/synthesis.h"
#include "src/report/synthesis_input.h"

namespace proofline::cli {
namespace {

struct StatusArgs {
  std::string ledger;
  bool json = false;
  bool unverified = false;
  std::string key;                   // --key VKEY
  std::vector<std::string> fail_on;  // gate states (report/gating.h)
  std::string junit;                 // JUnit XML file, if asked
  bool verify = false;               // recompute the whole ledger first
  bool ids = false;                  // only the claim ids (shell completion)
};

// One claim's lines of the text output.
std::string claim_text(const report::ClaimInput& input, const report::ClaimStatus& status) {
  std::ostringstream out;
  out << status.id << ": " << status.status << " (version " << status.version << "); rebuilds "
      << (status.rebuilds.verdict_name().empty() ? std::string("-")
                                                 : status.rebuilds.verdict_name())
      << " " << status.rebuilds.agree << "/" << status.rebuilds.total << "; skeptics "
      << status.skeptics.refuted << "/" << status.skeptics.total << " refute"
      << (status.stale ? "; STALE" : "")
      << (status.stale_agent ? " (an agent moved or changed since registration)" : "")
      << (status.mechanism.empty() ? "" : " · " + status.mechanism_text()) << "\n";
  for (const std::string& reason : status.reasons) out << "  why: " << visible_text(reason) << "\n";
  for (const std::string& id : status.unknown_ancestors) {
    out << "  depends on " << id << ", which is not registered\n";
  }
  for (const std::string& id : status.failing_ancestors) {
    out << "  depends on " << id << ", which does not hold\n";
  }
  for (const std::string& reason : status.stale_reasons) {
    out << "  stale: " << visible_text(reason) << "\n";
  }
  const claims::Claim& claim = input.claim;
  for (const std::string& line :
       report::margin_lines(claim.compiled ? &claim.compiled->rule : nullptr, status))
    out << "  " << visible_text(line) << "\n";
  return out.str();
}

// `statuses` are those of `inputs`, in the same order (synthesize). Each claim's text
// is rendered on every core into its own slot and printed in order.
void print_text(const std::vector<report::ClaimInput>& inputs,
                const std::vector<report::ClaimStatus>& statuses) {
  if (statuses.empty()) std::cout << "no claims registered\n";
  std::vector<std::string> texts(statuses.size());
  parallel_for(0, statuses.size(), thread_count(0),
               [&](std::size_t i) { texts[i] = claim_text(inputs[i], statuses[i]); });
  for (const std::string& text : texts) std::cout << text;
}

// json_text({"claims": [status_json of each]}), each claim's element rendered on
// every core: an element of the array is its own json_text with every line indented
// by two levels (no string holds a line break: JSON escapes it).
std::string claims_json_text(const std::vector<report::ClaimStatus>& statuses) {
  if (statuses.empty()) return json_text(nlohmann::json{{"claims", nlohmann::json::array()}});
  std::vector<std::string> elements(statuses.size());
  parallel_for(0, statuses.size(), thread_count(0), [&](std::size_t i) {
    const std::string text = json_text(report::status_json(statuses[i]));
    std::string& indented = elements[i];
    indented.reserve(text.size() + text.size() / 8);
    indented += "    ";
    for (char c : text) {
      indented += c;
      if (c == '\n') indented += "    ";
    }
  });
  std::string out = "{\n  \"claims\": [\n";
  for (std::size_t i = 0; i < elements.size(); ++i) {
    out += elements[i];
    out += i + 1 < elements.size() ? ",\n" : "\n";
  }
  return out + "  ]\n}";
}

// --fail-on and --junit: the exit status, 1 when a claim is in a gated state.
int apply_gate(const StatusArgs& args, ledger::Ledger& ledger,
               const report::LedgerContents& contents,
               const std::vector<report::ClaimStatus>& statuses) {
  const std::set<std::string> gate = report::parse_gate(args.fail_on);
  if (!args.junit.empty()) {
    report::JunitContext context;
    context.version = program_version();
    context.timestamp = utc_iso8601(std::chrono::system_clock::now(), UtcPrecision::kSeconds);
    ledger::TreeHead head;
    ledger::throw_unless_ok(ledger.current_head(&head));
    context.ledger_head = std::to_string(head.size) + ":" + to_hex(head.root);
    for (const claims::RegisteredClaim& claim : contents.claims)
      context.claim_hashes[claim.id] = claim.latest().hash;
    write_file_atomically(args.junit, report::junit_xml(statuses, gate, context));
  }
  int failing = 0;
  for (const report::ClaimStatus& status : statuses) {
    if (!report::failed_states(status, gate).empty()) ++failing;
  }
  if (failing > 0) {
    std::cerr << "proofline status: " << failing << (failing == 1 ? " claim is" : " claims are")
              << " in a --fail-on state\n";
    return kExitNegative;
  }
  return 0;
}

int run_status(const StatusArgs& args) {
  report::parse_gate(args.fail_on);  // a bad --fail-on is exit 2 before any work
  const std::string path = ledger_path(args.ledger);
  if (args.ids) {
    std::unique_ptr<ledger::Ledger> ledger = open_existing(path);
    for (const claims::RegisteredClaim& claim : claims::ClaimRegistry(*ledger).all())
      std::cout << claim.id << "\n";
    return 0;
  }
  std::unique_ptr<ledger::Ledger> ledger = open_verified(path, args.unverified, nullptr, args.key);
  if (args.verify) {
    // As `proofline verify`: every leaf, subtree, head and signed checkpoint recomputed.
    const ledger::VerifyReport report = ledger->verify(std::nullopt);
    if (!report.status.ok()) {
      if (!report.status.is_corruption()) ledger::throw_error(report.status);
      std::cerr << "proofline status: " << path << " does not verify: " << report.status.message()
                << "\n";
      return kExitNegative;
    }
  }
  report::LedgerContents& contents = kept_until_exit(report::read_ledger_contents(*ledger));
  const std::vector<report::ClaimInput>& inputs =
      kept_until_exit(report::claim_inputs(contents, claims::PlanOptions{}));
  // The verdicts are not read again: the newest of each job moves into its status.
  const std::vector<report::ClaimStatus>& statuses =
      kept_until_exit(report::synthesize(inputs, std::move(contents.verdicts)));
  if (!args.json) {
    print_text(inputs, statuses);
    return apply_gate(args, *ledger, contents, statuses);
  }
  std::cout << claims_json_text(statuses) << "\n";
  return apply_gate(args, *ledger, contents, statuses);
}

void add_status(CLI::App& app) {
  auto args = std::make_shared<StatusArgs>();
  CLI::App* command = app.add_subcommand(
      "status", "Per claim: status, rebuild agreement, skeptic refutations, staleness and why");
  add_ledger_option(*command, &args->ledger);
  add_reader_options(*command, &args->unverified, &args->key);
  command->add_flag("--json", args->json, "Machine-readable output");
  command
      ->add_option("--fail-on", args->fail_on,
                   "Exit 1 when a claim is in one of these states: comma-separated BROKEN, "
                   "CONTESTED, INCOMPLETE, INCONCLUSIVE, CONFIRMED, STALE (any case)")
      ->delimiter(',')
      ->type_name("STATES");
  command->add_option("--junit", args->junit,
                      "Write JUnit XML as pytest does: one testcase per claim; a --fail-on state "
                      "is an <error> when INCOMPLETE, a <failure> otherwise");
  command->add_flag("--ids", args->ids,
                    "Print only the registered claim ids, one a line (for shell completion)");
  command->add_flag("--verify", args->verify,
                    "First recompute the whole ledger as `proofline verify` does; exit 1 when "
                    "it does not verify (for CI)");
  set_run(*command, [args] { return run_status(*args); });
}

const CommandRegistration kRegistration("proofline", 40, add_status);

}  // namespace
}  // namespace proofline::cli
