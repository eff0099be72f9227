// Proofs from stored subtree hashes against RFC 9162 §2.1 written out plainly
// here: MTH, PATH (§2.1.3.1) and PROOF/SUBPROOF (§2.1.4.1) as recursive
// definitions over the leaf hashes, and the ledger's O(log n) heads and proofs
// against them.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "src/common/sha256.h"
#include "src/ledger/ledger.h"
#include "src/ledger/merkle.h"
#include "src/ledger/subtrees.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using Leaves = std::vector<Hash>;

Hash node(const Hash& left, const Hash& right) {
  return sha256(std::string(1, '\x01') + std::string(left.begin(), left.end()) +
                std::string(right.begin(), right.end()));
}

std::uint64_t split_point(std::uint64_t n) {  // largest power of two smaller than n
  std::uint64_t k = 1;
  while (k * 2 < n) k *= 2;
  return k;
}

// MTH(D[a:b]) of RFC 9162 §2.1.1 (leaves already hashed).
Hash mth(const Leaves& d, std::uint64_t a, std::uint64_t b) {
  if (b - a == 0) return sha256("");
  if (b - a == 1) return d[a];
  const std::uint64_t k = split_point(b - a);
  return node(mth(d, a, a + k), mth(d, a + k, b));
}

// PATH(m, D[a:b]) of §2.1.3.1.
Leaves path(std::uint64_t m, const Leaves& d, std::uint64_t a, std::uint64_t b) {
  if (b - a == 1) return {};
  const std::uint64_t k = split_point(b - a);
  Leaves out;
  if (m < k) {
    out = path(m, d, a, a + k);
    out.push_back(mth(d, a + k, b));
  } else {
    out = path(m - k, d, a + k, b);
    out.push_back(mth(d, a, a + k));
  }
  return out;
}

// SUBPROOF(m, D[a:b], flag) of §2.1.4.1.
Leaves subproof(std::uint64_t m, const Leaves& d, std::uint64_t a, std::uint64_t b, bool flag) {
  const std::uint64_t n = b - a;
  if (m == n) return flag ? Leaves{} : Leaves{mth(d, a, b)};
  const std::uint64_t k = split_point(n);
  Leaves out;
  if (m <= k) {
    out = subproof(m, d, a, a + k, flag);
    out.push_back(mth(d, a + k, b));
  } else {
    out = subproof(m - k, d, a + k, b, false);
    out.push_back(mth(d, a, a + k));
  }
  return out;
}

Leaves leaves_of(std::uint64_t n) {
  Leaves d;
  for (std::uint64_t i = 0; i < n; ++i)
    d.push_back(sha256(std::string(1, '\0') + std::to_string(i)));
  return d;
}

merkle::SubtreeSource source_of(const Leaves& d) {
  return [&d](int height, std::uint64_t index, Hash* hash) {
    const std::uint64_t a = index << height;
    const std::uint64_t b = (index + 1) << height;
    if (b > d.size()) return false;
    *hash = mth(d, a, b);
    return true;
  };
}

TEST(ProofsTest, RootsFromSubtreesMatchMthForEverySizeUpTo70) {
  const Leaves d = leaves_of(70);
  for (std::uint64_t n = 0; n <= 70; ++n) {
    Hash root{};
    ASSERT_TRUE(merkle::tree_root(n, source_of(d), &root));
    EXPECT_EQ(root, mth(d, 0, n)) << n;
  }
}

TEST(ProofsTest, InclusionProofsMatchPathForEveryLeafAndSize) {
  const Leaves d = leaves_of(40);
  for (std::uint64_t n = 1; n <= 40; ++n) {
    for (std::uint64_t m = 0; m < n; ++m) {
      Leaves proof;
      ASSERT_TRUE(merkle::inclusion_proof(m, n, source_of(d), &proof));
      EXPECT_EQ(proof, path(m, d, 0, n)) << m << " in " << n;
      EXPECT_TRUE(merkle::verify_inclusion(m, n, d[m], proof, mth(d, 0, n)));
    }
  }
}

TEST(ProofsTest, ConsistencyProofsMatchProofForEveryPairOfSizes) {
  const Leaves d = leaves_of(40);
  for (std::uint64_t n = 1; n <= 40; ++n) {
    for (std::uint64_t m = 1; m < n; ++m) {
      Leaves proof;
      ASSERT_TRUE(merkle::consistency_proof(m, n, source_of(d), &proof));
      EXPECT_EQ(proof, subproof(m, d, 0, n, true)) << m << " to " << n;
      EXPECT_TRUE(merkle::verify_consistency(m, n, mth(d, 0, m), mth(d, 0, n), proof));
    }
  }
}

TEST(ProofsTest, RfcExampleTreeOfSevenHasTheRfcProofShapes) {
  // RFC 9162 §2.1.5's example: the tree of 7 leaves a..g (d0..d6).
  const Leaves d = leaves_of(7);
  Leaves proof;
  ASSERT_TRUE(merkle::inclusion_proof(0, 7, source_of(d), &proof));  // PATH(0) = [b, h, l]
  EXPECT_EQ(proof, (Leaves{d[1], node(d[2], d[3]), node(node(d[4], d[5]), d[6])}));
  ASSERT_TRUE(merkle::inclusion_proof(3, 7, source_of(d), &proof));  // PATH(3) = [c, g, l]
  EXPECT_EQ(proof, (Leaves{d[2], node(d[0], d[1]), node(node(d[4], d[5]), d[6])}));
  ASSERT_TRUE(merkle::consistency_proof(3, 7, source_of(d), &proof));  // PROOF(3) = [c, d, g, l]
  EXPECT_EQ(proof, (Leaves{d[2], d[3], node(d[0], d[1]), node(node(d[4], d[5]), d[6])}));
  ASSERT_TRUE(merkle::consistency_proof(4, 7, source_of(d), &proof));  // PROOF(4) = [l]
  EXPECT_EQ(proof, (Leaves{node(node(d[4], d[5]), d[6])}));
  ASSERT_TRUE(merkle::consistency_proof(6, 7, source_of(d), &proof));  // PROOF(6) = [i, j, k]
  EXPECT_EQ(proof, (Leaves{node(d[4], d[5]), d[6], node(node(d[0], d[1]), node(d[2], d[3]))}));
}

// The ledger's stored subtrees give the proofs the definitions give over its leaves.
TEST(ProofsTest, LedgerHeadsAndProofsMatchTheDefinitionsOverItsLeaves) {
  testing::TempDir dir(/*prefer_memory=*/true);
  auto ledger = testing::open_ledger(dir.file("l.db"));
  // Batches of uneven sizes: subtrees are completed across transactions.
  int next = 0;
  for (int batch : {1, 7, 3, 30, 64, 1, 99, 2}) {
    std::vector<NewEntry> entries;
    for (int i = 0; i < batch; ++i) entries.push_back(testing::verdict("c", next++));
    ASSERT_LEDGER_OK(ledger->append_batch(entries, nullptr));
  }
  Leaves d;
  ASSERT_LEDGER_OK(ledger->for_each([&d](const Entry& entry) {
    d.push_back(testing::independent_leaf_hash(entry.seq, to_string(entry.kind), entry.claim_id,
                                               entry.time, entry.payload, entry.claims_map));
    return true;
  }));
  ASSERT_EQ(d.size(), 207u);
  for (std::uint64_t n : {1u, 2u, 15u, 16u, 17u, 128u, 200u, 207u}) {
    TreeHead head;
    ASSERT_LEDGER_OK(ledger->head_at(n, &head));
    EXPECT_EQ(head.root, mth(d, 0, n)) << n;
    for (std::uint64_t m : {0u, 1u, 7u, 16u, 100u, 199u, 206u}) {
      if (m >= n) continue;
      Leaves proof;
      ASSERT_LEDGER_OK(ledger->inclusion_proof(m, n, &proof));
      EXPECT_EQ(proof, path(m, d, 0, n)) << m << " in " << n;
      if (m == 0) continue;
      ASSERT_LEDGER_OK(ledger->consistency_proof(m, n, &proof));
      EXPECT_EQ(proof, subproof(m, d, 0, n, true)) << m << " to " << n;
    }
  }
  TreeHead current;
  ASSERT_LEDGER_OK(ledger->current_head(&current));
  EXPECT_EQ(current.size, 207u);
  EXPECT_EQ(current.root, mth(d, 0, 207));
  // Every stored subtree is the MTH of its leaves.
  const std::string count = testing::raw_query(dir.file("l.db"), "SELECT count(*) FROM tree_nodes");
  EXPECT_EQ(count, std::to_string(207 / 16 + 207 / 32 + 207 / 64 + 207 / 128));
  Hash stored{};
  ASSERT_LEDGER_OK(ledger->subtree_hash(6, 2, &stored));
  EXPECT_EQ(stored, mth(d, 128, 192));
  EXPECT_TRUE(
      ledger->subtree_hash(7, 1, &stored).is_not_found());  // leaves 128..255: not all there
}

}  // namespace
}  // namespace proofline::ledger
