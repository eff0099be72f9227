#include "src/ledger/subtrees.h"

#include "src/ledger/merkle.h"

namespace proofline::ledger::merkle {
namespace {

int height_of(std::uint64_t power_of_two) {
  int height = 0;
  while ((std::uint64_t{1} << height) < power_of_two) ++height;
  return height;
}

std::uint64_t largest_power_of_two_below(std::uint64_t n) {
  std::uint64_t k = 1;
  while (k << 1 < n) k <<= 1;
  return k;
}

bool path(std::uint64_t m, std::uint64_t begin, std::uint64_t end, const SubtreeSource& source,
          std::vector<Hash>* proof) {
  const std::uint64_t n = end - begin;
  if (n == 1) return true;
  const std::uint64_t k = largest_power_of_two_below(n);
  Hash sibling{};
  if (m < k) {
    return path(m, begin, begin + k, source, proof) &&
           range_root(begin + k, end, source, &sibling) && (proof->push_back(sibling), true);
  }
  return path(m - k, begin + k, end, source, proof) &&
         range_root(begin, begin + k, source, &sibling) && (proof->push_back(sibling), true);
}

bool subproof(std::uint64_t m, std::uint64_t begin, std::uint64_t end, bool complete,
              const SubtreeSource& source, std::vector<Hash>* proof) {
  const std::uint64_t n = end - begin;
  Hash hash{};
  if (m == n) {
    if (complete) return true;
    if (!range_root(begin, end, source, &hash)) return false;
    proof->push_back(hash);
    return true;
  }
  const std::uint64_t k = largest_power_of_two_below(n);
  if (m <= k) {
    return subproof(m, begin, begin + k, complete, source, proof) &&
           range_root(begin + k, end, source, &hash) && (proof->push_back(hash), true);
  }
  return subproof(m - k, begin + k, end, false, source, proof) &&
         range_root(begin, begin + k, source, &hash) && (proof->push_back(hash), true);
}

}  // namespace

Frontier::Frontier(std::uint64_t size, std::vector<Hash> edge)
    : edge_(std::move(edge)), size_(size) {
  for (int bit = 63; bit >= 0; --bit) {
    if (size >> bit & 1) heights_.push_back(bit);
  }
}

bool Frontier::load(std::uint64_t size, const SubtreeSource& source, Frontier* frontier) {
  std::vector<Hash> edge;
  std::uint64_t begin = 0;
  for (int bit = 63; bit >= 0; --bit) {
    if (!(size >> bit & 1)) continue;
    Hash hash{};
    if (!source(bit, begin >> bit, &hash)) return false;
    edge.push_back(hash);
    begin += std::uint64_t{1} << bit;
  }
  *frontier = Frontier(size, std::move(edge));
  return true;
}

void Frontier::add(const Hash& leaf, const std::function<void(const Subtree&)>& completed) {
  edge_.push_back(leaf);
  heights_.push_back(0);
  ++size_;
  while (heights_.size() >= 2 && heights_[heights_.size() - 1] == heights_[heights_.size() - 2]) {
    const Hash merged = node_hash(edge_[edge_.size() - 2], edge_.back());
    const int height = heights_.back() + 1;
    edge_.pop_back();
    heights_.pop_back();
    edge_.back() = merged;
    heights_.back() = height;
    if (completed) completed(Subtree{height, (size_ >> height) - 1, merged});
  }
}

Hash Frontier::root() const {
  if (edge_.empty()) return empty_root();
  Hash root = edge_.back();
  for (std::size_t i = edge_.size() - 1; i-- > 0;) root = node_hash(edge_[i], root);
  return root;
}

bool range_root(std::uint64_t begin, std::uint64_t end, const SubtreeSource& source, Hash* root) {
  // The perfect subtrees of the range, largest first, folded from the right.
  std::vector<Hash> parts;
  std::uint64_t at = begin;
  while (at < end) {
    std::uint64_t width = largest_power_of_two_below(end - at + 1);
    while (at % width != 0) width >>= 1;
    Hash hash{};
    if (!source(height_of(width), at / width, &hash)) return false;
    parts.push_back(hash);
    at += width;
  }
  Hash folded = parts.back();
  for (std::size_t i = parts.size() - 1; i-- > 0;) folded = node_hash(parts[i], folded);
  *root = folded;
  return true;
}

bool tree_root(std::uint64_t size, const SubtreeSource& source, Hash* root) {
  if (size == 0) {
    *root = empty_root();
    return true;
  }
  return range_root(0, size, source, root);
}

bool inclusion_proof(std::uint64_t index, std::uint64_t size, const SubtreeSource& source,
                     std::vector<Hash>* proof) {
  proof->clear();
  return index < size && path(index, 0, size, source, proof);
}

bool consistency_proof(std::uint64_t old_size, std::uint64_t new_size, const SubtreeSource& source,
                       std::vector<Hash>* proof) {
  proof->clear();
  if (old_size > new_size) return false;
  if (old_size == 0 || old_size == new_size) return true;
  return subproof(old_size, 0, new_size, true, source, proof);
}

}  // namespace proofline::ledger::merkle
