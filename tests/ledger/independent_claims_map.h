#pragma once
// The claims map (src/ledger/claims_map.h) recomputed for tests from the rows of
// an entries table, with OpenSSL's SHA-256 and the leaf definition of
// ledger_test_util.h, not with the code under test: per claim the chain over its
// base leaf hashes in seq order, its bucket (the first two bytes of SHA-256 of
// its id), the bucket hashes and the depth-16 tree over them.
#include <openssl/evp.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger::testing {

inline Sha256Digest openssl_sha256(const std::string& bytes) {
  Sha256Digest digest{};
  unsigned int size = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &size, EVP_sha256(), nullptr) != 1 ||
      size != digest.size()) {
    std::abort();
  }
  return digest;
}

inline std::string bytes_of(const Sha256Digest& digest) {
  return std::string(reinterpret_cast<const char*>(digest.data()), digest.size());
}

/// Upper-case hexadecimal, as SQLite's hex() prints a blob.
inline std::string hex_upper(const Sha256Digest& digest) {
  std::string hex = to_hex(digest);
  for (char& c : hex) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return hex;
}

struct IndependentRecord {
  std::uint64_t entries = 0;
  std::uint64_t claim_entries = 0;
  Sha256Digest chain{};
};

struct IndependentMap {
  std::map<std::string, IndependentRecord> records;          // sorted by id as bytes
  std::map<std::uint32_t, Sha256Digest> buckets;             // non-empty buckets
  std::vector<std::map<std::uint32_t, Sha256Digest>> nodes;  // by depth, non-empty subtrees
  std::vector<Sha256Digest> defaults;                        // by depth
  Sha256Digest root{};
};

inline std::uint32_t independent_bucket(const std::string& claim_id) {
  const Sha256Digest digest = openssl_sha256(claim_id);
  return (std::uint32_t{digest[0]} << 8) | digest[1];
}

inline void put_be(std::uint64_t value, int bytes, std::string* out) {
  for (int i = bytes - 1; i >= 0; --i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

/// The map of the entries in the file at `path` (every row, in seq order).
inline IndependentMap independent_map(const std::string& path) {
  IndependentMap map;
  const auto rows =
      rows_of(path, "SELECT seq, kind, claim_id, time, payload FROM entries ORDER BY seq");
  for (const auto& row : rows) {
    if (row[2].empty()) continue;  // a tree head belongs to no claim
    const Sha256Digest base =
        independent_leaf_hash(std::stoull(row[0]), row[1], row[2], row[3], row[4]);
    IndependentRecord& record = map.records[row[2]];
    record.chain = openssl_sha256(bytes_of(record.chain) + bytes_of(base));
    ++record.entries;
    if (row[1] == "claim_registered" || row[1] == "claim_amended") ++record.claim_entries;
  }
  std::map<std::uint32_t, std::string> encodings;
  for (const auto& [id, record] : map.records) {
    std::string& out = encodings[independent_bucket(id)];
    put_be(id.size(), 4, &out);
    out += id;
    put_be(record.entries, 8, &out);
    put_be(record.claim_entries, 8, &out);
    out += bytes_of(record.chain);
  }
  for (const auto& [bucket, encoding] : encodings) {
    map.buckets[bucket] = openssl_sha256(std::string(1, '\0') + encoding);
  }
  map.defaults.assign(17, {});
  map.defaults[16] = openssl_sha256(std::string(1, '\0'));
  for (int d = 15; d >= 0; --d) {
    map.defaults[d] = openssl_sha256(std::string(1, '\1') + bytes_of(map.defaults[d + 1]) +
                                     bytes_of(map.defaults[d + 1]));
  }
  map.nodes.assign(17, {});
  map.nodes[16] = map.buckets;
  for (int d = 15; d >= 0; --d) {
    for (const auto& [index, hash] : map.nodes[d + 1]) {
      const std::uint32_t parent = index >> 1;
      if (map.nodes[d].count(parent) != 0) continue;
      const auto child = [&](std::uint32_t at) {
        const auto found = map.nodes[d + 1].find(at);
        return found == map.nodes[d + 1].end() ? map.defaults[d + 1] : found->second;
      };
      map.nodes[d][parent] = openssl_sha256(std::string(1, '\1') + bytes_of(child(2 * parent)) +
                                            bytes_of(child(2 * parent + 1)));
    }
  }
  map.root = map.nodes[0].count(0) != 0 ? map.nodes[0].at(0) : map.defaults[0];
  return map;
}

}  // namespace proofline::ledger::testing
