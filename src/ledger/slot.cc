#include "src/ledger/slot.h"

namespace proofline::ledger::internal {

Slot slot_of(const NewEntry& entry) {
  Slot slot;
  switch (entry.kind) {
    case EntryKind::kClaimRegistered:
    case EntryKind::kClaimAmended: {
      if (!entry.payload.is_object()) return slot;
      const auto version = entry.payload.find("version");
      if (version != entry.payload.end() && version->is_number_integer()) {
        slot.type = Slot::Type::kVersion;
        slot.version = version->get<std::int64_t>();
      }
      return slot;
    }
    case EntryKind::kVerdict:
    case EntryKind::kTreeHead:
      if (entry.unique_key) {
        slot.type = Slot::Type::kKey;
        slot.key = entry.unique_key->text;
      }
      return slot;
  }
  return slot;
}

}  // namespace proofline::ledger::internal
