#pragma once
// RFC 6962 §2.1 Merkle tree hashing, as pure functions over leaf hashes.
//
//   MTH({})       = SHA-256()                        (the empty string)
//   leaf hash     = SHA-256(0x00 ‖ d)
//   MTH(D[n])     = SHA-256(0x01 ‖ MTH(D[0:k]) ‖ MTH(D[k:n])),  k the largest power of 2 < n
//
// Proofs are produced exactly as §2.1.1 (PATH) and §2.1.2 (PROOF / SUBPROOF)
// define them and checked with the verification algorithms of RFC 9162 §2.1.3.2
// and §2.1.4.2, which accept precisely the proofs RFC 6962 produces.
//
// Everything here works on leaf hashes, so the ledger can stream them out of
// SQLite; nothing here knows about entries or files.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "src/common/sha256.h"

namespace proofline::ledger::merkle {

using Hash = Sha256Digest;

/// MTH of the empty tree: SHA-256 of the empty string.
Hash empty_root();
/// SHA-256(0x00 ‖ data).
Hash leaf_hash(std::string_view data);
/// SHA-256(0x01 ‖ left ‖ right).
Hash node_hash(const Hash& left, const Hash& right);

/// The root of a tree that grows one leaf at a time, in O(1) amortised hashing
/// per leaf and O(log n) memory: it keeps the roots of the perfect subtrees that
/// a binary counter of the size would show (largest first). root() folds them
/// from the right, which is the RFC 6962 split at the largest power of two.
class RootBuilder {
 public:
  void add(const Hash& leaf);
  /// Number of leaves added.
  std::uint64_t size() const { return size_; }
  /// MTH of the leaves added so far; O(log n) node hashes.
  Hash root() const;

 private:
  std::vector<Hash> perfect_subtrees_;
  std::uint64_t size_ = 0;
};

/// MTH of `leaves[0:n]` (n = leaves.size()); O(n) node hashes.
Hash root(const std::vector<Hash>& leaves);
/// MTH of the `count` leaf hashes starting at `first`.
Hash root(const Hash* first, std::size_t count);

/// PATH(index, D[n]) of RFC 6962 §2.1.1 over all of `leaves`, leaf level first.
/// \pre index < leaves.size().
std::vector<Hash> inclusion_proof(std::uint64_t index, const std::vector<Hash>& leaves);

/// PROOF(old_size, D[n]) of RFC 6962 §2.1.2 over all of `leaves`.
/// Empty when old_size is 0 or equals leaves.size().
/// \pre old_size <= leaves.size().
std::vector<Hash> consistency_proof(std::uint64_t old_size, const std::vector<Hash>& leaves);

/// Whether `proof` shows that `leaf` is leaf `index` of the tree of `tree_size`
/// leaves whose root is `root` (RFC 9162 §2.1.3.2). False for index >= tree_size.
bool verify_inclusion(std::uint64_t index, std::uint64_t tree_size, const Hash& leaf,
                      const std::vector<Hash>& proof, const Hash& root);

/// Whether `proof` shows that the tree of `old_size` leaves with root `old_root`
/// is a prefix of the tree of `new_size` leaves with root `new_root` (RFC 9162
/// §2.1.4.2). Old size 0 is consistent with everything when `old_root` is the
/// empty root and the proof is empty; old_size > new_size never is.
bool verify_consistency(std::uint64_t old_size, std::uint64_t new_size, const Hash& old_root,
                        const Hash& new_root, const std::vector<Hash>& proof);

}  // namespace proofline::ledger::merkle
