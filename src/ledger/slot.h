#pragma once
// The writer's side of the column entries.slot (schema.sql): what an entry is
// unique under within its claim. A claim entry's slot is its payload's version,
// the ledger's own rule for claim histories (the table's CHECK holds the slot to
// the payload); any other entry's is the unique key its writer passed
// (NewEntry::unique_key), which the ledger never derives from the payload.
#include <cstdint>
#include <string>

#include "src/ledger/ledger.h"

namespace proofline::ledger::internal {

struct Slot {
  enum class Type {
    kNull,     // no key: unique under nothing
    kVersion,  // a claim entry: its payload's version (an integer)
    kKey,      // the writer's unique key (text)
  };
  Type type = Type::kNull;
  std::int64_t version = 0;
  std::string key;
};

/// The slot of `entry`. A claim entry whose version is not an integer gets a NULL
/// slot, which the CHECK refuses. Expects a payload canonical_json accepts.
Slot slot_of(const NewEntry& entry);

}  // namespace proofline::ledger::internal
