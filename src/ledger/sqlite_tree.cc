#include "src/ledger/sqlite_tree.h"

#include "src/ledger/sqlite_ledger.h"
#include "src/ledger/utc_time.h"

namespace proofline::ledger::internal {

Status SubtreeStore::prepare() {
  struct {
    Statement* statement;
    const char* sql;
  } const statements[] = {
      {&select_leaf_, "SELECT leaf_hash FROM entries WHERE seq = ?1"},
      {&select_leaf_range_,
       "SELECT seq, leaf_hash FROM entries WHERE seq >= ?1 AND seq < ?2 ORDER BY seq"},
      {&select_node_, "SELECT hash FROM tree_nodes WHERE height = ?1 AND idx = ?2"},
      {&insert_node_, "INSERT INTO tree_nodes (height, idx, hash) VALUES (?1, ?2, ?3)"},
  };
  for (const auto& [statement, sql] : statements) {
    if (statement->prepare(connection_->db(), sql) != SQLITE_OK) {
      return Status::corruption(
          connection_->path() + ": damaged ledger schema: " + sqlite3_errmsg(connection_->db()) +
          " (a ledger of schema 1 has no stored subtrees: see src/ledger/schema.sql)");
    }
  }
  return Status::success();
}

Status SubtreeStore::subtree_hash(int height, std::uint64_t index, Hash* hash) {
  const std::string name =
      "subtree (height " + std::to_string(height) + ", index " + std::to_string(index) + ")";
  if (height < 0 || height > 62 || index > (std::uint64_t{1} << (62 - height))) {
    return Status::invalid_argument(connection_->path() + ": no " + name);
  }
  const std::uint64_t begin = index << height;
  const std::uint64_t end = (index + 1) << height;
  if (height == 0) {
    StatementReset reset(&select_leaf_);
    select_leaf_.bind_int64(1, static_cast<std::int64_t>(index));
    const int rc = select_leaf_.step();
    if (rc == SQLITE_DONE)
      return Status::not_found(connection_->path() + ": no entry " + std::to_string(index));
    if (rc != SQLITE_ROW)
      return connection_->error("cannot read entry " + std::to_string(index), rc);
    if (!select_leaf_.column_hash(0, hash)) {
      return Status::corruption(connection_->path() + ": entry " + std::to_string(index) +
                                    ": stored leaf hash is not 32 bytes",
                                index);
    }
    return Status::success();
  }
  if (height < merkle::kStoredMinHeight) {
    StatementReset reset(&select_leaf_range_);
    select_leaf_range_.bind_int64(1, static_cast<std::int64_t>(begin));
    select_leaf_range_.bind_int64(2, static_cast<std::int64_t>(end));
    std::vector<Hash> leaves;
    int rc;
    while ((rc = select_leaf_range_.step()) == SQLITE_ROW) {
      const std::uint64_t seq = begin + leaves.size();
      Hash leaf{};
      if (select_leaf_range_.column_int64(0) != static_cast<std::int64_t>(seq) ||
          !select_leaf_range_.column_hash(1, &leaf)) {
        return Status::corruption(connection_->path() + ": entry " + std::to_string(seq) +
                                      " is missing or damaged (run proofline verify)",
                                  seq);
      }
      leaves.push_back(leaf);
    }
    if (rc != SQLITE_DONE) return connection_->error("cannot read entries", rc);
    if (leaves.size() != end - begin) {
      return Status::not_found(connection_->path() + ": " + name +
                               " is not complete: the ledger has fewer than " +
                               std::to_string(end) + " entries");
    }
    *hash = merkle::root(leaves);
    return Status::success();
  }
  StatementReset reset(&select_node_);
  select_node_.bind_int64(1, height);
  select_node_.bind_int64(2, static_cast<std::int64_t>(index));
  const int rc = select_node_.step();
  if (rc == SQLITE_DONE) {
    return Status::not_found(
        connection_->path() + ": " + name + " is not stored (leaves " + std::to_string(begin) +
        ".." + std::to_string(end - 1) +
        "): entries were added without the ledger's writer (run proofline verify)");
  }
  if (rc != SQLITE_ROW) return connection_->error("cannot read the " + name, rc);
  if (!select_node_.column_hash(0, hash)) {
    return Status::corruption(connection_->path() + ": stored " + name + " is not 32 bytes");
  }
  return Status::success();
}

merkle::SubtreeSource SubtreeStore::subtrees(Status* status) {
  return [this, status](int height, std::uint64_t index, Hash* hash) {
    *status = subtree_hash(height, index, hash);
    return status->ok();
  };
}

Status SubtreeStore::load_frontier(std::uint64_t size, merkle::Frontier* frontier) {
  Status status;
  merkle::Frontier::load(size, subtrees(&status), frontier);
  return status;
}

Status SubtreeStore::add_leaf(merkle::Frontier* frontier, const Hash& leaf) {
  Status status;
  frontier->add(leaf, [this, &status](const merkle::Subtree& subtree) {
    if (!status.ok() || subtree.height < merkle::kStoredMinHeight) return;
    StatementReset reset(&insert_node_);
    insert_node_.bind_int64(1, subtree.height);
    insert_node_.bind_int64(2, static_cast<std::int64_t>(subtree.index));
    insert_node_.bind_hash(3, subtree.hash);
    const int rc = insert_node_.step();
    if (rc != SQLITE_DONE) status = connection_->error("cannot store a subtree hash", rc);
  });
  return status;
}

Status SubtreeStore::head(std::uint64_t size, TreeHead* head) {
  Status status;
  Hash root{};
  if (!merkle::tree_root(size, subtrees(&status), &root)) return status;
  head->size = size;
  head->root = root;
  head->time = utc_now_iso8601();
  return Status::success();
}

Status SubtreeStore::root(std::uint64_t size, Hash* root) {
  Status status;
  merkle::tree_root(size, subtrees(&status), root);
  return status;
}

Status SubtreeStore::load_stored(std::vector<std::vector<Hash>>* by_height) {
  by_height->assign(64, {});
  Statement rows;
  if (rows.prepare(connection_->db(),
                   "SELECT height, idx, hash FROM tree_nodes ORDER BY height, idx") != SQLITE_OK) {
    return connection_->error("cannot read the stored subtree hashes", SQLITE_ERROR);
  }
  int rc;
  while ((rc = rows.step()) == SQLITE_ROW) {
    const std::int64_t height = rows.column_int64(0);
    const std::int64_t index = rows.column_int64(1);
    Hash hash{};
    if (height < merkle::kStoredMinHeight || height > 63 || !rows.column_hash(2, &hash)) {
      return Status::corruption(connection_->path() + ": stored subtree hash (height " +
                                std::to_string(height) + ", index " + std::to_string(index) +
                                ") is malformed: subtree hashes were written by hand");
    }
    auto& level = (*by_height)[static_cast<std::size_t>(height)];
    if (index != static_cast<std::int64_t>(level.size())) {
      const std::uint64_t first = level.size() << height;
      return Status::corruption(connection_->path() + ": stored subtree hash (height " +
                                    std::to_string(height) + ", entries from " +
                                    std::to_string(first) +
                                    ") is missing: subtree hashes were deleted",
                                first);
    }
    level.push_back(hash);
  }
  if (rc != SQLITE_DONE) return connection_->error("cannot read the stored subtree hashes", rc);
  return Status::success();
}

// The Ledger's reads of the tree, each in one snapshot.

Status SqliteLedger::subtree_hash(int height, std::uint64_t index, Hash* hash) {
  return tree_.subtree_hash(height, index, hash);
}

Status SqliteLedger::current_head(TreeHead* head) {
  ReadSnapshot snapshot(connection_.db());
  std::uint64_t size = 0;
  Status status = next_seq(&size);
  return status.ok() ? tree_.head(size, head) : status;
}

Status SqliteLedger::holds_at_least(std::uint64_t size, const std::string& what) {
  std::uint64_t count = 0;
  Status status = next_seq(&count);
  if (!status.ok() || count >= size) return status;
  return Status::invalid_argument(connection_.path() + ": " + what + "the ledger has " +
                                  std::to_string(count) + " entries, fewer than the tree size " +
                                  std::to_string(size));
}

Status SqliteLedger::head_at(std::uint64_t size, TreeHead* head) {
  ReadSnapshot snapshot(connection_.db());
  const Status status = holds_at_least(size, "");
  return status.ok() ? tree_.head(size, head) : status;
}

Status SqliteLedger::inclusion_proof(std::uint64_t index, std::uint64_t tree_size,
                                     std::vector<Hash>* proof) {
  if (index >= tree_size) {
    return Status::invalid_argument(connection_.path() +
                                    ": inclusion proof: expected an index below the tree size " +
                                    std::to_string(tree_size) + ", got " + std::to_string(index));
  }
  ReadSnapshot snapshot(connection_.db());
  Status status = holds_at_least(tree_size, "inclusion proof: ");
  if (status.ok()) merkle::inclusion_proof(index, tree_size, tree_.subtrees(&status), proof);
  return status;
}

Status SqliteLedger::consistency_proof(std::uint64_t old_size, std::uint64_t new_size,
                                       std::vector<Hash>* proof) {
  if (old_size > new_size) {
    return Status::invalid_argument(connection_.path() +
                                    ": consistency proof: expected old size <= new size, got " +
                                    std::to_string(old_size) + " > " + std::to_string(new_size));
  }
  ReadSnapshot snapshot(connection_.db());
  Status status = holds_at_least(new_size, "consistency proof: ");
  if (status.ok()) merkle::consistency_proof(old_size, new_size, tree_.subtrees(&status), proof);
  return status;
}

}  // namespace proofline::ledger::internal
