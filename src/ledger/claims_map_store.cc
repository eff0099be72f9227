#include "src/ledger/claims_map_store.h"

#include <set>

#include "src/ledger/merkle.h"

namespace proofline::ledger::internal {
namespace {

using claims_map::kDepth;
using claims_map::Record;

// One statement each for the 16 siblings of a path and the 17 nodes on it: an
// append touches a claim's path once, and a statement's step costs more than
// the b-tree look-up it makes.
const std::string& path_query() {
  // OR of equalities: SQLite searches the primary key once per term (a row-value
  // IN over VALUES would scan the table).
  static const std::string sql = [] {
    std::string text = "SELECT depth, idx, hash FROM claims_map_nodes WHERE ";
    for (int i = 0; i < kDepth; ++i) {
      text += (i == 0 ? "" : " OR ") + std::string("(depth = ?") + std::to_string(2 * i + 1) +
              " AND idx = ?" + std::to_string(2 * i + 2) + ")";
    }
    return text;
  }();
  return sql;
}

const std::string& path_upsert() {
  static const std::string sql = [] {
    std::string text = "INSERT INTO claims_map_nodes (depth, idx, hash) VALUES ";
    for (int i = 0; i <= kDepth; ++i) {
      text += (i == 0 ? "" : ", ") + std::string("(?") + std::to_string(3 * i + 1) + ", ?" +
              std::to_string(3 * i + 2) + ", ?" + std::to_string(3 * i + 3) + ")";
    }
    return text + " ON CONFLICT (depth, idx) DO UPDATE SET hash = excluded.hash";
  }();
  return sql;
}

std::string node_text(int depth, std::uint32_t index) {
  return depth == kDepth
             ? "bucket " + std::to_string(index)
             : "node (depth " + std::to_string(depth) + ", index " + std::to_string(index) + ")";
}

}  // namespace

Status ClaimsMapStore::prepare() {
  const struct {
    Statement* statement;
    const char* sql;
  } statements[] = {
      {&select_bucket_,
       "SELECT claim_id, entries, claim_entries, chain, bucket FROM claims_map_records "
       "WHERE bucket = ?1 ORDER BY claim_id"},
      {&select_path_, path_query().c_str()},
      {&insert_record_,
       "INSERT INTO claims_map_records (claim_id, bucket, entries, claim_entries, chain) "
       "VALUES (?1, ?2, ?3, ?4, ?5)"},
      {&upsert_node_,
       "INSERT INTO claims_map_nodes (depth, idx, hash) VALUES (?1, ?2, ?3) "
       "ON CONFLICT (depth, idx) DO UPDATE SET hash = excluded.hash"},
      {&delete_node_, "DELETE FROM claims_map_nodes WHERE depth = ?1 AND idx = ?2"},
      {&upsert_record_,
       "INSERT INTO claims_map_records (claim_id, bucket, entries, claim_entries, chain) "
       "VALUES (?1, ?2, ?3, ?4, ?5) ON CONFLICT (claim_id) DO UPDATE SET bucket = "
       "excluded.bucket, entries = excluded.entries, claim_entries = excluded.claim_entries, "
       "chain = excluded.chain"},
      {&upsert_path_, path_upsert().c_str()},
  };
  for (const auto& [statement, sql] : statements) {
    if (statement->prepare(connection_->db(), sql) != SQLITE_OK) {
      return Status::corruption(connection_->path() + ": damaged ledger schema (claims map): " +
                                sqlite3_errmsg(connection_->db()));
    }
  }
  return Status::success();
}

Status ClaimsMapStore::proof_of(const std::string& claim_id, claims_map::Proof* proof) {
  const std::string& path = connection_->path();
  proof->bucket = claims_map::bucket_of(claim_id);
  proof->records.clear();
  {
    StatementReset reset(&select_bucket_);
    select_bucket_.bind_int64(1, proof->bucket);
    int rc;
    while ((rc = select_bucket_.step()) == SQLITE_ROW) {
      Record record;
      record.claim_id.assign(select_bucket_.column_text(0));
      const std::int64_t entries = select_bucket_.column_int64(1);
      const std::int64_t claim_entries = select_bucket_.column_int64(2);
      if (entries <= 0 || claim_entries < 0 || !select_bucket_.column_hash(3, &record.chain) ||
          claims_map::bucket_of(record.claim_id) != proof->bucket) {
        return Status::corruption(path + ": the claims map's record of claim '" + record.claim_id +
                                  "' is malformed or in the wrong bucket (the map was edited)");
      }
      record.entries = static_cast<std::uint64_t>(entries);
      record.claim_entries = static_cast<std::uint64_t>(claim_entries);
      proof->records.push_back(std::move(record));
    }
    if (rc != SQLITE_DONE) return connection_->error("cannot read the claims map", rc);
  }
  for (int depth = kDepth; depth >= 1; --depth) {
    proof->siblings[static_cast<std::size_t>(depth - 1)] = claims_map::default_hash(depth);
  }
  StatementReset reset(&select_path_);
  for (int depth = kDepth; depth >= 1; --depth) {
    const int i = kDepth - depth;
    select_path_.bind_int64(2 * i + 1, depth);
    select_path_.bind_int64(2 * i + 2, (proof->bucket >> (kDepth - depth)) ^ 1);
  }
  int rc;
  while ((rc = select_path_.step()) == SQLITE_ROW) {
    const std::int64_t depth = select_path_.column_int64(0);
    const std::uint32_t index = static_cast<std::uint32_t>(select_path_.column_int64(1));
    Hash& hash = proof->siblings[static_cast<std::size_t>(depth - 1)];
    if (depth < 1 || depth > kDepth || !select_path_.column_hash(2, &hash)) {
      return Status::corruption(path + ": the claims map's " +
                                node_text(static_cast<int>(depth), index) +
                                " is not 32 bytes (the map was edited)");
    }
  }
  if (rc != SQLITE_DONE) return connection_->error("cannot read the claims map", rc);
  return Status::success();
}

Status ClaimsMapStore::put_record(const Record& record, std::uint32_t bucket) {
  StatementReset reset(&insert_record_);
  insert_record_.bind_text(1, record.claim_id);
  insert_record_.bind_int64(2, bucket);
  insert_record_.bind_int64(3, static_cast<std::int64_t>(record.entries));
  insert_record_.bind_int64(4, static_cast<std::int64_t>(record.claim_entries));
  insert_record_.bind_hash(5, record.chain);
  const int rc = insert_record_.step();
  if (rc != SQLITE_DONE) return connection_->error("cannot update the claims map", rc);
  return Status::success();
}

Status ClaimsMapStore::put_node(int depth, std::uint32_t index, const Hash& hash) {
  const bool empty = hash == claims_map::default_hash(depth);
  Statement& statement = empty ? delete_node_ : upsert_node_;
  StatementReset reset(&statement);
  statement.bind_int64(1, depth);
  statement.bind_int64(2, index);
  if (!empty) statement.bind_hash(3, hash);
  const int rc = statement.step();
  if (rc != SQLITE_DONE) return connection_->error("cannot update the claims map", rc);
  return Status::success();
}

Status ClaimsMapStore::store_record(const claims_map::Proof& proof, const Record& changed,
                                    Hash* root) {
  {
    StatementReset reset(&upsert_record_);
    upsert_record_.bind_text(1, changed.claim_id);
    upsert_record_.bind_int64(2, proof.bucket);
    upsert_record_.bind_int64(3, static_cast<std::int64_t>(changed.entries));
    upsert_record_.bind_int64(4, static_cast<std::int64_t>(changed.claim_entries));
    upsert_record_.bind_hash(5, changed.chain);
    const int rc = upsert_record_.step();
    if (rc != SQLITE_DONE) return connection_->error("cannot update the claims map", rc);
  }
  // The path's hashes live until the statement is reset (bound SQLITE_STATIC).
  std::array<Hash, kDepth + 1> path;
  path[kDepth] = claims_map::bucket_hash(proof.records);
  std::uint32_t index = proof.bucket;
  StatementReset reset(&upsert_path_);
  for (int depth = kDepth; depth >= 0; --depth) {
    const int i = kDepth - depth;
    upsert_path_.bind_int64(3 * i + 1, depth);
    upsert_path_.bind_int64(3 * i + 2, index);
    upsert_path_.bind_hash(3 * i + 3, path[static_cast<std::size_t>(depth)]);
    if (depth == 0) break;
    const Hash& sibling = proof.siblings[static_cast<std::size_t>(depth - 1)];
    const Hash& hash = path[static_cast<std::size_t>(depth)];
    path[static_cast<std::size_t>(depth - 1)] =
        (index & 1) == 0 ? merkle::node_hash(hash, sibling) : merkle::node_hash(sibling, hash);
    index >>= 1;
  }
  const int rc = upsert_path_.step();
  if (rc != SQLITE_DONE) return connection_->error("cannot update the claims map", rc);
  *root = path[0];
  return Status::success();
}

Status ClaimsMapStore::write_all(const claims_map::Builder& built) {
  Status status = connection_->exec("DELETE FROM claims_map_records; DELETE FROM claims_map_nodes;",
                                    "cannot build the claims map");
  for (const auto& [id, record] : built.records()) {
    if (status.ok()) status = put_record(record, claims_map::bucket_of(id));
  }
  for (int depth = 0; status.ok() && depth <= kDepth; ++depth) {
    for (const auto& [index, hash] : built.nodes()[static_cast<std::size_t>(depth)]) {
      if (status.ok()) status = put_node(depth, index, hash);
    }
  }
  return status;
}

Status ClaimsMapStore::compare(const claims_map::Builder& built, std::string* difference) {
  difference->clear();
  // Records: every stored one must be built, and as many as built.
  Statement records;
  Statement nodes;
  if (records.prepare(connection_->db(),
                      "SELECT claim_id, entries, claim_entries, chain, bucket FROM "
                      "claims_map_records ORDER BY claim_id") != SQLITE_OK ||
      nodes.prepare(connection_->db(), "SELECT depth, idx, hash FROM claims_map_nodes") !=
          SQLITE_OK) {
    return Status::corruption(connection_->path() + ": damaged ledger schema (claims map): " +
                              sqlite3_errmsg(connection_->db()));
  }
  std::set<std::string> seen;
  int rc;
  while ((rc = records.step()) == SQLITE_ROW) {
    Record stored;
    stored.claim_id.assign(records.column_text(0));
    stored.entries = static_cast<std::uint64_t>(records.column_int64(1));
    stored.claim_entries = static_cast<std::uint64_t>(records.column_int64(2));
    const bool hash_ok = records.column_hash(3, &stored.chain);
    const auto it = built.records().find(stored.claim_id);
    if (it == built.records().end()) {
      *difference =
          "the claims map holds a record of claim '" + stored.claim_id + "', which has no entries";
      return Status::success();
    }
    if (!hash_ok || it->second != stored ||
        records.column_int64(4) != claims_map::bucket_of(stored.claim_id)) {
      *difference = "the claims map's record of claim '" + stored.claim_id + "' records " +
                    std::to_string(stored.entries) + " entries, chain " +
                    (hash_ok ? to_hex(stored.chain) : std::string("(malformed)")) +
                    "; its entries give " + std::to_string(it->second.entries) + ", chain " +
                    to_hex(it->second.chain);
      return Status::success();
    }
    seen.insert(stored.claim_id);
  }
  if (rc != SQLITE_DONE) return connection_->error("cannot read the claims map", rc);
  if (seen.size() != built.records().size()) {
    for (const auto& [id, record] : built.records()) {
      if (seen.count(id) == 0) {
        *difference = "the claims map has no record of claim '" + id + "', which has " +
                      std::to_string(record.entries) + " entries";
        return Status::success();
      }
    }
  }
  std::uint64_t stored_nodes = 0;
  while ((rc = nodes.step()) == SQLITE_ROW) {
    const std::int64_t depth = nodes.column_int64(0);
    const std::int64_t index = nodes.column_int64(1);
    Hash hash{};
    const bool hash_ok = nodes.column_hash(2, &hash);
    if (depth < 0 || depth > kDepth || index < 0) {
      *difference = "the claims map holds a node outside its tree (depth " + std::to_string(depth) +
                    ", index " + std::to_string(index) + ")";
      return Status::success();
    }
    const auto& level = built.nodes()[static_cast<std::size_t>(depth)];
    const auto it = level.find(static_cast<std::uint32_t>(index));
    if (it == level.end() || !hash_ok || it->second != hash) {
      *difference = "the claims map's " +
                    node_text(static_cast<int>(depth), static_cast<std::uint32_t>(index)) +
                    " differs from the one its entries give";
      return Status::success();
    }
    ++stored_nodes;
  }
  if (rc != SQLITE_DONE) return connection_->error("cannot read the claims map", rc);
  std::uint64_t expected_nodes = 0;
  for (int depth = 0; depth <= kDepth; ++depth) {
    for (const auto& [index, hash] : built.nodes()[static_cast<std::size_t>(depth)]) {
      if (hash != claims_map::default_hash(depth)) ++expected_nodes;
    }
  }
  if (stored_nodes != expected_nodes) {
    *difference = "the claims map holds " + std::to_string(stored_nodes) +
                  " nodes where its entries give " + std::to_string(expected_nodes) +
                  " (a node was deleted)";
  }
  return Status::success();
}

}  // namespace proofline::ledger::internal
