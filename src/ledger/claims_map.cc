#include "src/ledger/claims_map.h"

#include <algorithm>
#include <cstring>
#include <map>

#include "src/ledger/merkle.h"

namespace proofline::ledger::claims_map {
namespace {

void append_be(std::uint64_t value, int bytes, std::string* out) {
  for (int i = bytes - 1; i >= 0; --i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

std::string_view view(const Hash& hash) {
  return {reinterpret_cast<const char*>(hash.data()), hash.size()};
}

}  // namespace

Hash chain_next(const Hash& chain, const Hash& base_leaf) {
  // On the stack: verify folds one chain step per entry.
  std::array<char, 64> bytes;
  std::memcpy(bytes.data(), chain.data(), 32);
  std::memcpy(bytes.data() + 32, base_leaf.data(), 32);
  return sha256(std::string_view(bytes.data(), bytes.size()));
}

Hash base_leaf_hash(const Entry& entry) {
  if (!entry.claims_map) return entry.leaf_hash;
  return merkle::leaf_hash(
      entry_bytes(entry.seq, entry.kind, entry.claim_id, entry.time, entry.payload));
}

void add_entry(Record* record, EntryKind kind, const Hash& base_leaf) {
  record->chain = chain_next(record->chain, base_leaf);
  ++record->entries;
  if (kind == EntryKind::kClaimRegistered || kind == EntryKind::kClaimAmended) {
    ++record->claim_entries;
  }
}

std::uint32_t bucket_of(const std::string& claim_id) {
  const Hash digest = sha256(claim_id);
  return (std::uint32_t{digest[0]} << 8) | digest[1];
}

Hash bucket_hash(const std::vector<Record>& records) {
  std::string bytes;
  for (const Record& record : records) {
    append_be(record.claim_id.size(), 4, &bytes);
    bytes += record.claim_id;
    append_be(record.entries, 8, &bytes);
    append_be(record.claim_entries, 8, &bytes);
    bytes.append(view(record.chain));
  }
  return sha256(0x00, bytes);
}

const Hash& default_hash(int depth) {
  static const std::array<Hash, kDepth + 1> defaults = [] {
    std::array<Hash, kDepth + 1> hashes{};
    hashes[kDepth] = bucket_hash({});
    for (int d = kDepth - 1; d >= 0; --d) {
      hashes[d] = merkle::node_hash(hashes[d + 1], hashes[d + 1]);
    }
    return hashes;
  }();
  return defaults.at(static_cast<std::size_t>(depth));
}

Hash root_of_path(std::uint32_t bucket, const Hash& bucket_hash,
                  const std::array<Hash, kDepth>& siblings) {
  Hash hash = bucket_hash;
  std::uint32_t index = bucket;
  for (int depth = kDepth; depth >= 1; --depth) {
    const Hash& sibling = siblings[static_cast<std::size_t>(depth - 1)];
    hash = (index & 1) == 0 ? merkle::node_hash(hash, sibling) : merkle::node_hash(sibling, hash);
    index >>= 1;
  }
  return hash;
}

Hash Proof::root() const { return root_of_path(bucket, bucket_hash(records), siblings); }

const Record* Proof::find(const std::string& claim_id) const {
  for (const Record& record : records) {
    if (record.claim_id == claim_id) return &record;
  }
  return nullptr;
}

void Builder::add(const std::string& claim_id, EntryKind kind, const Hash& base_leaf) {
  if (claim_id.empty()) return;
  auto [it, inserted] = records_.try_emplace(claim_id);
  if (inserted) it->second.claim_id = claim_id;
  add_entry(&it->second, kind, base_leaf);
}

void Builder::finish() {
  std::map<std::uint32_t, std::vector<const Record*>> buckets;
  for (const auto& [id, record] : records_) buckets[bucket_of(id)].push_back(&record);
  nodes_.assign(kDepth + 1, {});
  for (auto& [bucket, members] : buckets) {
    std::sort(members.begin(), members.end(),
              [](const Record* a, const Record* b) { return a->claim_id < b->claim_id; });
    std::vector<Record> sorted;
    sorted.reserve(members.size());
    for (const Record* record : members) sorted.push_back(*record);
    nodes_[kDepth][bucket] = bucket_hash(sorted);
  }
  for (int depth = kDepth - 1; depth >= 0; --depth) {
    auto& level = nodes_[static_cast<std::size_t>(depth)];
    for (const auto& [index, hash] : nodes_[static_cast<std::size_t>(depth + 1)]) {
      const std::uint32_t parent = index >> 1;
      if (level.count(parent) != 0) continue;
      const auto& below = nodes_[static_cast<std::size_t>(depth + 1)];
      const auto child = [&](std::uint32_t at) {
        const auto found = below.find(at);
        return found == below.end() ? default_hash(depth + 1) : found->second;
      };
      level[parent] = merkle::node_hash(child(parent << 1), child((parent << 1) | 1));
    }
  }
  nodes_[0].try_emplace(0, default_hash(0));
}

}  // namespace proofline::ledger::claims_map
