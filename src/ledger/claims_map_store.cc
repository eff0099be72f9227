#include "src/ledger/claims_map_store.h"

#include <set>

#include "src/ledger/merkle.h"

namespace proofline::ledger::internal {
namespace {

using claims_map::kDepth;
using claims_map::Record;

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
      {&select_node_, "SELECT hash FROM claims_map_nodes WHERE depth = ?1 AND idx = ?2"},
      {&delete_bucket_, "DELETE FROM claims_map_records WHERE bucket = ?1"},
      {&insert_record_,
       "INSERT INTO claims_map_records (claim_id, bucket, entries, claim_entries, chain) "
       "VALUES (?1, ?2, ?3, ?4, ?5)"},
      {&upsert_node_,
       "INSERT INTO claims_map_nodes (depth, idx, hash) VALUES (?1, ?2, ?3) "
       "ON CONFLICT (depth, idx) DO UPDATE SET hash = excluded.hash"},
      {&delete_node_, "DELETE FROM claims_map_nodes WHERE depth = ?1 AND idx = ?2"},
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
  std::uint32_t index = proof->bucket;
  for (int depth = kDepth; depth >= 1; --depth) {
    const std::uint32_t sibling = index ^ 1;
    Hash& hash = proof->siblings[static_cast<std::size_t>(depth - 1)];
    StatementReset reset(&select_node_);
    select_node_.bind_int64(1, depth);
    select_node_.bind_int64(2, sibling);
    const int rc = select_node_.step();
    if (rc == SQLITE_DONE) {
      hash = claims_map::default_hash(depth);
    } else if (rc != SQLITE_ROW) {
      return connection_->error("cannot read the claims map", rc);
    } else if (!select_node_.column_hash(0, &hash)) {
      return Status::corruption(path + ": the claims map's " + node_text(depth, sibling) +
                                " is not 32 bytes (the map was edited)");
    }
    index >>= 1;
  }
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

Status ClaimsMapStore::store_bucket(const claims_map::Proof& proof, Hash* root) {
  {
    StatementReset reset(&delete_bucket_);
    delete_bucket_.bind_int64(1, proof.bucket);
    const int rc = delete_bucket_.step();
    if (rc != SQLITE_DONE) return connection_->error("cannot update the claims map", rc);
  }
  for (const Record& record : proof.records) {
    Status status = put_record(record, proof.bucket);
    if (!status.ok()) return status;
  }
  Hash hash = claims_map::bucket_hash(proof.records);
  std::uint32_t index = proof.bucket;
  for (int depth = kDepth; depth >= 0; --depth) {
    Status status = put_node(depth, index, hash);
    if (!status.ok()) return status;
    if (depth == 0) break;
    const Hash& sibling = proof.siblings[static_cast<std::size_t>(depth - 1)];
    hash = (index & 1) == 0 ? merkle::node_hash(hash, sibling) : merkle::node_hash(sibling, hash);
    index >>= 1;
  }
  *root = hash;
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
