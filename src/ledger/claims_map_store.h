#pragma once
// The claims map's tables (schema.sql: claims_map_records, claims_map_nodes) over
// one Connection: the proof of one claim, the update of one claim's record and
// path, and the whole map written or compared (claims_map.h for the hashing).
// Internal: callers use ledger.h. Reads and writes run in the caller's
// transaction or snapshot; nothing read here is trusted until the caller checks
// the root it gives against a signed one.

#include <array>
#include <string>

#include "src/ledger/claims_map.h"
#include "src/ledger/sqlite_connection.h"
#include "src/ledger/sqlite_statement.h"

namespace proofline::ledger::internal {

class ClaimsMapStore {
 public:
  explicit ClaimsMapStore(Connection* connection) : connection_(connection) {}

  /// Only for a file of schema 5 (the tables exist).
  [[nodiscard]] Status prepare();
  /// The stored records of `claim_id`'s bucket and the siblings of its path.
  [[nodiscard]] Status proof_of(const std::string& claim_id, claims_map::Proof* proof);
  /// Stores `changed`, a record of `proof`'s bucket, and the hashes of the path
  /// from the bucket (whose records are now `proof.records`, `changed` among them)
  /// to the root, which it returns. The bucket's other records are as stored
  /// (the caller proved them). \pre proof.records sorted by claim id.
  [[nodiscard]] Status store_record(const claims_map::Proof& proof,
                                    const claims_map::Record& changed, Hash* root);
  /// Replaces both tables by `built` (finished).
  [[nodiscard]] Status write_all(const claims_map::Builder& built);
  /// Empty when both tables hold exactly `built` (finished), else what differs first.
  [[nodiscard]] Status compare(const claims_map::Builder& built, std::string* difference);

 private:
  [[nodiscard]] Status put_record(const claims_map::Record& record, std::uint32_t bucket);
  [[nodiscard]] Status put_node(int depth, std::uint32_t index, const Hash& hash);

  Connection* connection_;
  Statement select_bucket_;
  Statement select_path_;
  Statement insert_record_;
  Statement upsert_record_;
  Statement upsert_node_;
  Statement upsert_path_;
  Statement delete_node_;
};

}  // namespace proofline::ledger::internal
