#include "src/claims/verdict_key.h"

#include <utility>

#include "src/claims/verdict.h"
#include "src/common/canonical_json.h"

namespace proofline::claims {
namespace {

using nlohmann::json;

// The value at `key` as canonical JSON, or null when absent.
std::string value_text(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? "null" : canonical_json(*it);
}

std::string describe(const std::optional<ledger::UniqueKey>& key) {
  return key ? "'" + key->text + "'" : "none";
}

}  // namespace

bool decides_job(const json& payload) {
  if (!payload.is_object()) return false;
  const auto inputs_key = payload.find("inputs_key");
  if (inputs_key == payload.end() || inputs_key->is_null()) return false;
  const auto verdict = payload.find("verdict");
  if (verdict == payload.end() || verdict->is_null()) return false;
  return !(verdict->is_string() &&
           verdict->get_ref<const std::string&>() == to_string(Verdict::kError));
}

std::optional<ledger::UniqueKey> verdict_unique_key(const json& payload) {
  if (!decides_job(payload)) return std::nullopt;
  return ledger::UniqueKey{"[" + value_text(payload, "claim_version") + "," +
                           canonical_json(payload.at("inputs_key")) + "," +
                           value_text(payload, "rerun_of") + "]"};
}

ledger::NewEntry verdict_entry(const std::string& claim_id, json payload) {
  ledger::NewEntry entry{ledger::EntryKind::kVerdict, claim_id, std::move(payload)};
  entry.unique_key = verdict_unique_key(entry.payload);
  return entry;
}

std::string decisive_key_prefix(int claim_version, const std::string& inputs_key) {
  return "[" + std::to_string(claim_version) + "," + canonical_json(json(inputs_key)) + ",";
}

ledger::Status check_verdict_key(const ledger::Entry& entry, const json& payload,
                                 const std::string& file) {
  const std::optional<ledger::UniqueKey> expected = verdict_unique_key(payload);
  if (expected == entry.unique_key) return ledger::Status::success();
  return ledger::Status::corruption(
      file + ": ledger entry " + std::to_string(entry.seq) + " (verdict of claim \"" +
          entry.claim_id + "\"): stored unique key " + describe(entry.unique_key) + ", expected " +
          describe(expected) +
          " from its payload (the key was written by another program or edited)",
      entry.seq);
}

}  // namespace proofline::claims
