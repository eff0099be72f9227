#include "src/report/synthesis_input.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "src/claims/verdict_key.h"
#include "src/claims/verdict_reader.h"
#include "src/common/canonical_json.h"
#include "src/common/error.h"
#include "src/common/json_file.h"
#include "src/common/parallel_for.h"
#include "src/common/pipeline.h"
#include "src/common/sha256.h"
#include "src/ledger/status_error.h"

namespace proofline::report {
namespace {

namespace fs = std::filesystem;

// Nothing for a record whose verdict or role is not a known name (claims/verdict.h
// throws other_error for those): such a record never counted for any job, and
// verify names the entry that should not be there.
std::optional<RecordedVerdict> verdict_from_entry(const ledger::Entry& entry,
                                                  const std::string& file) {
  RecordedVerdict verdict;
  verdict.claim_id = entry.claim_id;
  verdict.seq = entry.seq;
  verdict.time = entry.time;
  // A payload of the plain shape is read straight into its record; any other is
  // parsed whole below, which decides it as before (claims/verdict_reader.h).
  if (std::optional<claims::PlainVerdict> plain = claims::read_plain_verdict(entry.payload)) {
    ledger::throw_unless_ok(claims::check_verdict_key(entry, plain->key_fields, file));
    verdict.record = std::move(plain->record);
    return verdict;
  }
  try {
    nlohmann::json payload = entry.payload_json();
    // A verdict counts for its job only under the key its payload gives it.
    const ledger::Status key = claims::check_verdict_key(entry, payload, file);
    ledger::throw_unless_ok(key);
    verdict.record = claims::verdict_record_from(std::move(payload));
  } catch (const nlohmann::json::other_error&) {
    return std::nullopt;
  } catch (const nlohmann::json::exception& error) {
    // The ledger is damaged there (verify names the entry too): exit 1, not bad input.
    ledger::throw_error(ledger::Status::corruption(
        file + ": ledger entry " + std::to_string(entry.seq) + " (verdict of claim \"" +
            entry.claim_id + "\"): expected a verdict record, found " + error.what(),
        entry.seq));
  }
  return verdict;
}

// The earliest version of the unbroken run of versions, ending at the latest, whose
// decision rule is the latest's.
RuleFrozen rule_frozen_of(const claims::RegisteredClaim& claim) {
  std::size_t first = claim.versions.size() - 1;
  if (first > 0) {  // one version alone is its own run: no rule to compare
    const nlohmann::json rule = decision_rule_of(claim.latest().document);
    while (first > 0 && decision_rule_of(claim.versions[first - 1].document) == rule) --first;
  }
  const claims::RegisteredVersion& version = claim.versions[first];
  return RuleFrozen{version.version, version.seq, version.time};
}

}  // namespace

namespace {

// One claim or verdict entry of a whole read, parsed: its version, or its verdict
// (none for a verdict that never counts), or what reading the verdict threw.
struct ParsedEntry {
  std::unique_ptr<claims::ParsedVersion> version;
  std::unique_ptr<RecordedVerdict> verdict;
  std::exception_ptr verdict_failure;
};

ParsedEntry parsed_entry(const ledger::Entry& entry, const std::string& file) {
  ParsedEntry parsed;
  if (entry.kind == ledger::EntryKind::kVerdict) {
    try {
      if (std::optional<RecordedVerdict> verdict = verdict_from_entry(entry, file)) {
        parsed.verdict = std::make_unique<RecordedVerdict>(std::move(*verdict));
      }
    } catch (...) {
      parsed.verdict_failure = std::current_exception();
    }
    return parsed;
  }
  parsed.version = std::make_unique<claims::ParsedVersion>();
  parsed.version->claim_id = entry.claim_id;
  parsed.version->status = claims::registered_version_of(entry, file, &parsed.version->version);
  return parsed;
}

}  // namespace

LedgerContents read_ledger_contents(ledger::Ledger& ledger) {
  // One scan reads (and checks) every entry; the claim entries and verdicts are
  // parsed on every core while it goes on. As before the scan's own failure comes
  // first, then the first bad claim entry in ledger order, then the first bad verdict.
  const std::string& file = ledger.path();
  Pipeline<ledger::Entry, ParsedEntry> parse(
      thread_count(0), [&](ledger::Entry& entry) { return parsed_entry(entry, file); });
  ledger::throw_unless_ok(ledger.for_each([&](const ledger::Entry& entry) {
    if (entry.kind == ledger::EntryKind::kVerdict ||
        entry.kind == ledger::EntryKind::kClaimRegistered ||
        entry.kind == ledger::EntryKind::kClaimAmended) {
      parse.push(entry);
    }
    return true;
  }));
  std::vector<ParsedEntry> parsed = parse.finish();
  std::vector<claims::ParsedVersion> versions;
  std::size_t verdicts = 0;
  for (ParsedEntry& entry : parsed) {
    if (entry.version) versions.push_back(std::move(*entry.version));
    if (entry.verdict) ++verdicts;
  }
  std::vector<std::string> order;
  std::map<std::string, claims::RegisteredClaim> claims =
      claims::claims_of(std::move(versions), &order);
  LedgerContents contents;
  contents.claims.reserve(order.size());
  for (const std::string& id : order) contents.claims.push_back(std::move(claims[id]));
  for (const ParsedEntry& entry : parsed) {
    if (entry.verdict_failure) std::rethrow_exception(entry.verdict_failure);
  }
  contents.verdicts.reserve(verdicts);
  for (ParsedEntry& entry : parsed) {
    if (entry.verdict) contents.verdicts.push_back(std::move(*entry.verdict));
  }
  return contents;
}

LedgerContents read_claim_contents(ledger::Ledger& ledger, const std::string& id) {
  LedgerContents contents;
  claims::ClaimRegistry registry(ledger);
  std::vector<ledger::Entry> entries;
  // The synthesis of `id` follows depends_on to every ancestor, and explained_by one
  // step (a mechanism's own status only).
  std::set<std::string> wanted{id};
  std::vector<std::pair<std::string, bool>> pending{{id, true}};  // (id, follow explained_by)
  while (!pending.empty()) {
    const auto [next, follow_explained_by] = pending.back();
    pending.pop_back();
    std::optional<claims::RegisteredClaim> claim = registry.find(next, &entries);
    if (!claim) {
      if (next == id) return LedgerContents{};
      continue;
    }
    const claims::Claim latest = claims::claim_from_registered(*claim, claim->latest());
    for (const std::string& parent : latest.depends_on) {
      if (wanted.insert(parent).second) pending.emplace_back(parent, false);
    }
    if (follow_explained_by) {
      for (const std::string& mechanism : latest.explained_by) {
        if (wanted.insert(mechanism).second) pending.emplace_back(mechanism, false);
      }
    }
    contents.claims.push_back(std::move(*claim));
  }
  std::sort(contents.claims.begin(), contents.claims.end(),
            [](const claims::RegisteredClaim& a, const claims::RegisteredClaim& b) {
              return a.versions.front().seq < b.versions.front().seq;
            });
  std::sort(entries.begin(), entries.end(),
            [](const ledger::Entry& a, const ledger::Entry& b) { return a.seq < b.seq; });
  for (const ledger::Entry& entry : entries) {
    if (std::optional<RecordedVerdict> verdict = verdict_from_entry(entry, ledger.path())) {
      contents.verdicts.push_back(std::move(*verdict));
    }
  }
  return contents;
}

std::vector<RecordedVerdict> verdicts_of(const LedgerContents& contents, const std::string& id) {
  std::vector<RecordedVerdict> verdicts;
  for (const RecordedVerdict& verdict : contents.verdicts) {
    if (verdict.claim_id == id) verdicts.push_back(verdict);
  }
  return verdicts;
}

namespace {

// The hash of the claim file now at `path`: a file whose document hashes to the
// registered version's is that version, which claim_from_registered has validated
// already, so only a file that differs is validated again (for its problem). A file
// holding the registered document itself, number for number, has its hash without
// building its document or forming its canonical bytes (json_text_is: the answer
// read_json_file and identical_json would give).
std::string disk_hash_of(const std::string& path, const claims::RegisteredVersion& registered) {
  const std::string text = read_text_file(path, kMaxJsonFileBytes);
  if (json_text_is(text, registered.document)) return registered.hash;
  const nlohmann::json document = parse_json_text(text, path);
  if (identical_json(document, registered.document)) return registered.hash;
  const std::string hash = sha256_hex(canonical_json(document));
  return hash == registered.hash ? hash : claims::load_claim_file(path).hash;
}

ClaimInput claim_input(const claims::RegisteredClaim& registered,
                       const claims::PlanOptions& options) {
  const claims::RegisteredVersion& latest = registered.latest();
  ClaimInput input;
  input.claim = claims::claim_from_registered(registered, latest);
  input.version = latest.version;
  if (!latest.source_path.empty()) {
    try {
      input.disk_hash = disk_hash_of(latest.source_path, latest);
    } catch (const InputError& problem) {
      // A file that is gone is not checked; one that is there is a problem.
      std::error_code error;
      if (fs::exists(latest.source_path, error)) input.disk_problem = problem.what();
    }
  }
  input.planned = claims::plan_jobs(input.claim, input.version, options);
  input.check_agents = true;
  input.registered_agents = latest.agents;
  input.rule_frozen = rule_frozen_of(registered);
  return input;
}

}  // namespace

std::vector<ClaimInput> claim_inputs(const LedgerContents& contents, claims::PlanOptions options,
                                     int threads) {
  options.tolerate_missing = true;
  if (!options.agent_lookups) options.agent_lookups = std::make_shared<claims::AgentLookups>();
  if (options.default_model_path.empty() && options.default_model_sha256.empty()) {
    options.default_model_sha256 = claims::embedded_model_sha256();
  }
  std::vector<ClaimInput> inputs(contents.claims.size());
  parallel_for(0, inputs.size(), thread_count(threads),
               [&](std::size_t i) { inputs[i] = claim_input(contents.claims[i], options); });
  return inputs;
}

std::vector<ClaimStatus> current_statuses(ledger::Ledger& ledger,
                                          const claims::PlanOptions& options) {
  const LedgerContents contents = read_ledger_contents(ledger);
  return synthesize(claim_inputs(contents, options), contents.verdicts);
}

}  // namespace proofline::report
