#pragma once
// RFC 9162 §2.1 trees computed from the hashes of perfect subtrees, so that a
// head or a proof costs O(log n) stored hashes instead of every leaf.
//
// A perfect subtree (height h, index i) covers leaves [i·2^h, (i+1)·2^h); its
// hash is MTH of those leaves. The ledger stores the hashes of those of height
// >= kStoredMinHeight (table tree_nodes); smaller ones are rehashed from at most
// 2^(kStoredMinHeight-1) leaf hashes. Tiles of height 8 (c2sp.org/tlog-tiles)
// are read from the same table: a level-L tile holds subtrees of height 8L.

#include <cstdint>
#include <functional>
#include <vector>

#include "src/common/sha256.h"

namespace proofline::ledger::merkle {

using Hash = Sha256Digest;

/// Subtrees of this height and above are stored; 4 keeps the table at n/8 rows.
inline constexpr int kStoredMinHeight = 4;

struct Subtree {
  int height = 0;
  std::uint64_t index = 0;
  Hash hash{};
};

/// Gives the hash of perfect subtree (height, index); false when it cannot (the
/// source keeps its own error).
using SubtreeSource = std::function<bool(int height, std::uint64_t index, Hash* hash)>;

/// The right edge of a growing tree: the perfect subtrees a binary counter of
/// the size shows, largest first. add() reports each subtree it completes.
class Frontier {
 public:
  Frontier() = default;
  /// Starts from a tree of `size` leaves whose right-edge subtrees are `edge`
  /// (largest first, one per set bit of size).
  Frontier(std::uint64_t size, std::vector<Hash> edge);
  /// Builds the edge of a tree of `size` leaves from `source`.
  static bool load(std::uint64_t size, const SubtreeSource& source, Frontier* frontier);

  /// Adds a leaf; `completed` (when set) is called for every subtree of height >= 1
  /// that this leaf completes, smallest first.
  void add(const Hash& leaf, const std::function<void(const Subtree&)>& completed = nullptr);
  std::uint64_t size() const { return size_; }
  /// MTH of the tree so far (the empty root for size 0).
  Hash root() const;

 private:
  std::vector<Hash> edge_;
  std::vector<int> heights_;
  std::uint64_t size_ = 0;
};

/// MTH(D[begin:end]) for a range whose begin is a multiple of the smallest power
/// of two >= end - begin (every range the RFC's recursion visits); begin < end.
bool range_root(std::uint64_t begin, std::uint64_t end, const SubtreeSource& source, Hash* root);
/// MTH(D[0:size]); the empty root for size 0.
bool tree_root(std::uint64_t size, const SubtreeSource& source, Hash* root);
/// PATH(index, D[0:size]) of RFC 6962 §2.1.1 (RFC 9162 §2.1.3.1 order). \pre index < size.
bool inclusion_proof(std::uint64_t index, std::uint64_t size, const SubtreeSource& source,
                     std::vector<Hash>* proof);
/// PROOF(old_size, D[0:new_size]) of RFC 6962 §2.1.2 (RFC 9162 §2.1.4.1); empty
/// when old_size is 0 or equals new_size. \pre old_size <= new_size.
bool consistency_proof(std::uint64_t old_size, std::uint64_t new_size, const SubtreeSource& source,
                       std::vector<Hash>* proof);

}  // namespace proofline::ledger::merkle
