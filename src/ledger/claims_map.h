#pragma once
// The claims map: an authenticated map from claim id to a digest of all of the
// claim's entries, whose root the last leaf of every append transaction carries
// (ledger.h, entry_bytes' claims_map), so that every signed checkpoint covers it.
// A reader of one claim proves with it that the entries it found through the
// claim index are all of the claim's entries, or that the claim has none.
// Pure functions and values; the tables live in claims_map_store.h.
//
//   record(A)   = (A, entries k, claim entries c, chain_k), where chain_0 is 32 zero
//                 bytes and chain_i = SHA-256(chain_{i-1} ‖ base_leaf_hash_i) over
//                 A's entries in seq order; the base leaf hash is the RFC 6962 leaf
//                 hash of the entry's leaf bytes without a claims_map field (so
//                 the root an entry carries is not hashed into its own chain); c
//                 counts its claim_registered and claim_amended entries.
//   bucket(A)   = the first 16 bits (big-endian) of SHA-256(A): 65 536 buckets.
//   bucket hash = SHA-256(0x00 ‖ enc(r_1) ‖ … ‖ enc(r_m)) over the bucket's records
//                 sorted by claim id as bytes, enc(r) = u32be(len A) ‖ A ‖ u64be(k)
//                 ‖ u64be(c) ‖ chain; an empty bucket hashes SHA-256(0x00).
//   node hash   = SHA-256(0x01 ‖ left ‖ right) in a perfect binary tree of depth
//                 16 over the buckets (depth 16: the buckets, depth 0: the root);
//                 an empty subtree's hash is the fixed default of its depth.
// A proof for A is the records of A's bucket and the 16 sibling hashes of its
// path: it shows A's record, or that A has none.

#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "src/ledger/ledger.h"

namespace proofline::ledger::claims_map {

inline constexpr int kDepth = 16;
inline constexpr std::uint32_t kBuckets = std::uint32_t{1} << kDepth;

struct Record {
  std::string claim_id;
  std::uint64_t entries = 0;
  std::uint64_t claim_entries = 0;  // claim_registered and claim_amended entries
  Hash chain{};                     // 32 zero bytes before the first entry

  bool operator==(const Record& other) const {
    return claim_id == other.claim_id && entries == other.entries &&
           claim_entries == other.claim_entries && chain == other.chain;
  }
  bool operator!=(const Record& other) const { return !(*this == other); }
};

/// chain_k from chain_{k-1} and the k-th entry's base leaf hash.
Hash chain_next(const Hash& chain, const Hash& base_leaf);
/// The entry's base leaf hash: its stored leaf hash when its leaf carries no
/// claims_map (\pre the caller checked that hash), else the leaf hash of its leaf
/// bytes without the field. Throws std::invalid_argument as entry_bytes does.
Hash base_leaf_hash(const Entry& entry);
/// `record` with one more entry of `kind` whose base leaf hash is `base_leaf`.
void add_entry(Record* record, EntryKind kind, const Hash& base_leaf);

std::uint32_t bucket_of(const std::string& claim_id);
/// \pre `records` sorted by claim id (bytes), all of one bucket.
Hash bucket_hash(const std::vector<Record>& records);
/// The hash of an empty subtree whose top is at `depth` (0..kDepth).
const Hash& default_hash(int depth);
/// The root of the empty map.
inline const Hash& empty_root() { return default_hash(0); }

/// What a reader or writer loads to prove one claim's record (or its absence).
struct Proof {
  std::uint32_t bucket = 0;
  std::vector<Record> records;  // the bucket's, sorted by claim id
  /// siblings[d - 1]: the sibling of the path's node at depth d (1..kDepth).
  std::array<Hash, kDepth> siblings{};

  /// The root these records and siblings give.
  Hash root() const;
  /// The record of `claim_id` in the bucket, or null (absent).
  const Record* find(const std::string& claim_id) const;
};

/// The root of the path from a bucket whose hash is `bucket_hash` up through `siblings`.
Hash root_of_path(std::uint32_t bucket, const Hash& bucket_hash,
                  const std::array<Hash, kDepth>& siblings);

/// The whole map built from every entry in seq order (verify, migration, and the
/// first signed append of a file whose last leaf carries no root).
class Builder {
 public:
  /// Adds an entry of `claim_id` (entries of no claim, tree heads, are skipped).
  void add(const std::string& claim_id, EntryKind kind, const Hash& base_leaf);
  /// Computes every node; call once, after the last add.
  void finish();
  /// After finish(): the root, and each non-default node by depth (0..kDepth).
  const Hash& root() const { return nodes_[0].at(0); }
  const std::vector<std::unordered_map<std::uint32_t, Hash>>& nodes() const { return nodes_; }
  const std::unordered_map<std::string, Record>& records() const { return records_; }

 private:
  std::unordered_map<std::string, Record> records_;
  std::vector<std::unordered_map<std::uint32_t, Hash>> nodes_;  // non-default only, root always
};

}  // namespace proofline::ledger::claims_map
