#pragma once
// The writer's side of the column entries.slot (schema.sql): what an entry is
// unique under within its claim, computed from the payload in memory so that
// SQLite parses the payload only to check it (the table's CHECK). The rule is
// schema.sql's, written a second time here; the CHECK refuses any row where the
// two disagree, and migration.cc computes the same slots for version-2 files.
#include <cstdint>
#include <string>

#include "src/ledger/ledger.h"

namespace proofline::ledger::internal {

struct Slot {
  enum class Type {
    kNull,      // a verdict without an inputs_key, a tree head
    kVersion,   // a claim entry: its payload's version (an integer)
    kJobKey,    // a decisive verdict of a job: [claim_version,inputs_key,rerun_of]
    kMinusSeq,  // any other verdict of a job: -1 - seq, known once seq is
  };
  Type type = Type::kNull;
  std::int64_t version = 0;
  std::string job_key;
};

/// The slot of `entry`. A claim entry whose version is not an integer gets a NULL
/// slot, which the CHECK refuses. Expects a payload canonical_json accepts.
Slot slot_of(const NewEntry& entry);

}  // namespace proofline::ledger::internal
