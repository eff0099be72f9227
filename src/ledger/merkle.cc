#include "src/ledger/merkle.h"

#include <array>
#include <cstring>
#include <string>

namespace proofline::ledger::merkle {
namespace {

constexpr std::uint8_t kLeafPrefix = 0x00;
constexpr std::uint8_t kNodePrefix = 0x01;

// The largest power of two strictly less than n; n >= 2.
std::size_t split_point(std::size_t n) {
  std::size_t k = 1;
  while (k << 1 < n) k <<= 1;
  return k;
}

bool is_power_of_two(std::uint64_t n) { return n != 0 && (n & (n - 1)) == 0; }

// PATH(m, D[first : first + count]), appended leaf level first.
void append_path(std::size_t m, const Hash* first, std::size_t count, std::vector<Hash>* path) {
  if (count <= 1) return;
  const std::size_t k = split_point(count);
  if (m < k) {
    append_path(m, first, k, path);
    path->push_back(root(first + k, count - k));
  } else {
    append_path(m - k, first + k, count - k, path);
    path->push_back(root(first, k));
  }
}

// SUBPROOF(m, D[first : first + count], complete).
void append_subproof(std::size_t m, const Hash* first, std::size_t count, bool complete,
                     std::vector<Hash>* proof) {
  if (m == count) {
    if (!complete) proof->push_back(root(first, count));
    return;
  }
  const std::size_t k = split_point(count);
  if (m <= k) {
    append_subproof(m, first, k, complete, proof);
    proof->push_back(root(first + k, count - k));
  } else {
    append_subproof(m - k, first + k, count - k, false, proof);
    proof->push_back(root(first, k));
  }
}

}  // namespace

Hash empty_root() { return sha256(std::string_view()); }

// SHA-256 is src/common/sha256.h's, which fetches the algorithm once and reuses one
// context per thread. A message laid out contiguously is one digest update instead
// of two or three: verify hashes a node for every level of every checkpoint's root,
// and the per-update cost is a third of such a digest.
Hash leaf_hash(std::string_view data) {
  std::array<char, 512> message;
  if (data.size() >= message.size()) return sha256(kLeafPrefix, data);
  message[0] = static_cast<char>(kLeafPrefix);
  std::memcpy(message.data() + 1, data.data(), data.size());
  return sha256(std::string_view(message.data(), data.size() + 1));
}

Hash node_hash(const Hash& left, const Hash& right) {
  std::array<char, 1 + 2 * sizeof(Hash)> message;
  message[0] = static_cast<char>(kNodePrefix);
  std::memcpy(message.data() + 1, left.data(), left.size());
  std::memcpy(message.data() + 1 + left.size(), right.data(), right.size());
  return sha256(std::string_view(message.data(), message.size()));
}

void RootBuilder::add(const Hash& leaf) {
  perfect_subtrees_.push_back(leaf);
  ++size_;
  // Each trailing zero bit of the new size is a pair of equal subtrees to merge.
  for (std::uint64_t s = size_; (s & 1) == 0; s >>= 1) {
    const Hash right = perfect_subtrees_.back();
    perfect_subtrees_.pop_back();
    perfect_subtrees_.back() = node_hash(perfect_subtrees_.back(), right);
  }
}

Hash RootBuilder::root() const {
  if (perfect_subtrees_.empty()) return empty_root();
  Hash acc = perfect_subtrees_.back();
  for (std::size_t i = perfect_subtrees_.size() - 1; i-- > 0;) {
    acc = node_hash(perfect_subtrees_[i], acc);
  }
  return acc;
}

Hash root(const Hash* first, std::size_t count) {
  RootBuilder builder;
  for (std::size_t i = 0; i < count; ++i) builder.add(first[i]);
  return builder.root();
}

Hash root(const std::vector<Hash>& leaves) { return root(leaves.data(), leaves.size()); }

std::vector<Hash> inclusion_proof(std::uint64_t index, const std::vector<Hash>& leaves) {
  std::vector<Hash> path;
  if (index >= leaves.size()) return path;
  append_path(static_cast<std::size_t>(index), leaves.data(), leaves.size(), &path);
  return path;
}

std::vector<Hash> consistency_proof(std::uint64_t old_size, const std::vector<Hash>& leaves) {
  std::vector<Hash> proof;
  if (old_size == 0 || old_size >= leaves.size()) return proof;
  append_subproof(static_cast<std::size_t>(old_size), leaves.data(), leaves.size(), true, &proof);
  return proof;
}

bool verify_inclusion(std::uint64_t index, std::uint64_t tree_size, const Hash& leaf,
                      const std::vector<Hash>& proof, const Hash& root) {
  if (index >= tree_size) return false;
  std::uint64_t fn = index;
  std::uint64_t sn = tree_size - 1;
  Hash r = leaf;
  for (const Hash& p : proof) {
    if (sn == 0) return false;
    if ((fn & 1) != 0 || fn == sn) {
      r = node_hash(p, r);
      while ((fn & 1) == 0 && fn != 0) {
        fn >>= 1;
        sn >>= 1;
      }
    } else {
      r = node_hash(r, p);
    }
    fn >>= 1;
    sn >>= 1;
  }
  return sn == 0 && r == root;
}

bool verify_consistency(std::uint64_t old_size, std::uint64_t new_size, const Hash& old_root,
                        const Hash& new_root, const std::vector<Hash>& proof) {
  if (old_size > new_size) return false;
  if (old_size == 0) return proof.empty() && old_root == empty_root();
  if (old_size == new_size) return proof.empty() && old_root == new_root;

  std::vector<Hash> path;
  path.reserve(proof.size() + 1);
  // A power-of-two old tree is itself a node of the new tree, so the proof omits it.
  if (is_power_of_two(old_size)) path.push_back(old_root);
  path.insert(path.end(), proof.begin(), proof.end());
  if (path.empty()) return false;

  std::uint64_t fn = old_size - 1;
  std::uint64_t sn = new_size - 1;
  while ((fn & 1) != 0) {
    fn >>= 1;
    sn >>= 1;
  }
  Hash fr = path[0];
  Hash sr = path[0];
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Hash& c = path[i];
    if (sn == 0) return false;
    if ((fn & 1) != 0 || fn == sn) {
      fr = node_hash(c, fr);
      sr = node_hash(c, sr);
      while ((fn & 1) == 0 && fn != 0) {
        fn >>= 1;
        sn >>= 1;
      }
    } else {
      sr = node_hash(sr, c);
    }
    fn >>= 1;
    sn >>= 1;
  }
  return fr == old_root && sr == new_root && sn == 0;
}

}  // namespace proofline::ledger::merkle
