#include "src/ledger/slot.h"

#include "src/common/canonical_json.h"

namespace proofline::ledger::internal {
namespace {

// The value at `key` as json_extract writes it inside a multi-path result: the
// payload's own (canonical) text of it, or null when absent.
std::string extracted(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? "null" : canonical_json(*it);
}

}  // namespace

Slot slot_of(const NewEntry& entry) {
  Slot slot;
  const nlohmann::json& payload = entry.payload;
  if (!payload.is_object()) return slot;
  switch (entry.kind) {
    case EntryKind::kClaimRegistered:
    case EntryKind::kClaimAmended: {
      const auto version = payload.find("version");
      if (version != payload.end() && version->is_number_integer()) {
        slot.type = Slot::Type::kVersion;
        slot.version = version->get<std::int64_t>();
      }
      return slot;
    }
    case EntryKind::kVerdict: {
      const auto key = payload.find("inputs_key");
      if (key == payload.end() || key->is_null()) return slot;
      // SQL's json_extract(payload, '$.verdict') <> 'ERROR': true for any value but
      // null and the string ERROR.
      const auto verdict = payload.find("verdict");
      const bool decisive =
          verdict != payload.end() && !verdict->is_null() &&
          !(verdict->is_string() && verdict->get_ref<const std::string&>() == "ERROR");
      if (!decisive) {
        slot.type = Slot::Type::kMinusSeq;
        return slot;
      }
      slot.type = Slot::Type::kJobKey;
      slot.job_key = "[" + extracted(payload, "claim_version") + "," + canonical_json(*key) + "," +
                     extracted(payload, "rerun_of") + "]";
      return slot;
    }
    case EntryKind::kTreeHead:
      return slot;
  }
  return slot;
}

}  // namespace proofline::ledger::internal
