#pragma once
// The ledger's Merkle tree from stored subtree hashes (table tree_nodes, schema.sql):
// heads and proofs in O(log n) reads, and the subtrees each append completes.
// Internal: callers use ledger.h.
//
// Contract: the hash of every perfect subtree of height >= merkle::kStoredMinHeight
// is stored by the transaction that completes it (add_leaf); a lower one is
// computed from the stored leaf hashes. Reads run in the caller's transaction or
// snapshot. A missing or malformed stored hash is a Status naming the subtree
// (NotFound for one never stored, Corruption for one damaged).

#include <cstdint>
#include <vector>

#include "src/ledger/ledger.h"
#include "src/ledger/merkle.h"
#include "src/ledger/sqlite_connection.h"
#include "src/ledger/sqlite_statement.h"
#include "src/ledger/subtrees.h"

namespace proofline::ledger::internal {

class SubtreeStore {
 public:
  explicit SubtreeStore(Connection* connection) : connection_(connection) {}

  [[nodiscard]] Status prepare();
  /// MTH of perfect subtree (height, index): leaves [index·2^height, (index+1)·2^height).
  [[nodiscard]] Status subtree_hash(int height, std::uint64_t index, Hash* hash);
  /// A SubtreeSource over the stored hashes; the first failure lands in *status.
  merkle::SubtreeSource subtrees(Status* status);
  /// The right edge of the first `size` entries.
  [[nodiscard]] Status load_frontier(std::uint64_t size, merkle::Frontier* frontier);
  /// Adds a leaf to `frontier`, storing every subtree of stored height it completes.
  [[nodiscard]] Status add_leaf(merkle::Frontier* frontier, const Hash& leaf);
  /// The head (now) and the root of the first `size` entries.
  [[nodiscard]] Status head(std::uint64_t size, TreeHead* head);
  [[nodiscard]] Status root(std::uint64_t size, Hash* root);
  /// Every stored subtree hash by height, each level checked for gaps (verify).
  [[nodiscard]] Status load_stored(std::vector<std::vector<Hash>>* by_height);

 private:
  Connection* connection_;
  Statement select_leaf_;
  Statement select_leaf_range_;
  Statement select_node_;
  Statement insert_node_;
};

}  // namespace proofline::ledger::internal
