// RFC 6962 §2.1 proofs, checked against a deliberately naive transcription of the
// RFC's recursive definitions (MTH, PATH, PROOF/SUBPROOF) over raw leaf data, for
// every tree size 1..64 and every leaf index / pair of sizes, and against the
// reference roots that Certificate Transparency publishes.
#include "src/ledger/merkle.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "src/common/sha256.h"

namespace proofline::ledger::merkle {
namespace {

// ---- the naive reference: strings in, strings out, straight from the RFC ----

using Bytes = std::string;
using Data = std::vector<Bytes>;

Bytes naive_sha256(const Bytes& bytes) {
  const Sha256Digest digest = sha256(std::string_view(bytes));
  return Bytes(digest.begin(), digest.end());
}

std::size_t naive_k(std::size_t n) {  // largest power of two smaller than n
  std::size_t k = 1;
  while (2 * k < n) k *= 2;
  return k;
}

Data slice(const Data& d, std::size_t begin, std::size_t end) {
  return Data(d.begin() + static_cast<std::ptrdiff_t>(begin),
              d.begin() + static_cast<std::ptrdiff_t>(end));
}

Bytes naive_mth(const Data& d) {
  if (d.empty()) return naive_sha256("");
  if (d.size() == 1) return naive_sha256(Bytes(1, '\x00') + d[0]);
  const std::size_t k = naive_k(d.size());
  return naive_sha256(Bytes(1, '\x01') + naive_mth(slice(d, 0, k)) +
                      naive_mth(slice(d, k, d.size())));
}

std::vector<Bytes> naive_path(std::size_t m, const Data& d) {
  if (d.size() == 1) return {};
  const std::size_t k = naive_k(d.size());
  std::vector<Bytes> path;
  if (m < k) {
    path = naive_path(m, slice(d, 0, k));
    path.push_back(naive_mth(slice(d, k, d.size())));
  } else {
    path = naive_path(m - k, slice(d, k, d.size()));
    path.push_back(naive_mth(slice(d, 0, k)));
  }
  return path;
}

std::vector<Bytes> naive_subproof(std::size_t m, const Data& d, bool b) {
  const std::size_t n = d.size();
  if (m == n) return b ? std::vector<Bytes>{} : std::vector<Bytes>{naive_mth(d)};
  const std::size_t k = naive_k(n);
  std::vector<Bytes> proof;
  if (m <= k) {
    proof = naive_subproof(m, slice(d, 0, k), b);
    proof.push_back(naive_mth(slice(d, k, n)));
  } else {
    proof = naive_subproof(m - k, slice(d, k, n), false);
    proof.push_back(naive_mth(slice(d, 0, k)));
  }
  return proof;
}

std::vector<Bytes> naive_proof(std::size_t m, const Data& d) { return naive_subproof(m, d, true); }

// ---- adapters ----

Hash as_hash(const Bytes& bytes) {
  Hash hash{};
  EXPECT_EQ(bytes.size(), hash.size());
  std::copy(bytes.begin(), bytes.end(), hash.begin());
  return hash;
}

std::vector<Hash> as_hashes(const std::vector<Bytes>& list) {
  std::vector<Hash> hashes;
  for (const Bytes& bytes : list) hashes.push_back(as_hash(bytes));
  return hashes;
}

constexpr std::size_t kMaxSize = 64;

// Distinct leaf data of varied lengths, including the empty string.
Data make_data(std::size_t n) {
  Data d;
  for (std::size_t i = 0; i < n; ++i)
    d.push_back(Bytes(i % 5, static_cast<char>('a' + i % 26)) + std::to_string(i));
  d[0] = "";
  return d;
}

std::vector<Hash> leaf_hashes(const Data& d) {
  std::vector<Hash> leaves;
  for (const Bytes& data : d) leaves.push_back(leaf_hash(data));
  return leaves;
}

Hash flipped(Hash hash) {
  hash[7] ^= 0x40;
  return hash;
}

TEST(MerkleTest, EmptyRootIsSha256OfTheEmptyString) {
  EXPECT_EQ(to_hex(empty_root()),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(root(std::vector<Hash>{}), empty_root());
  EXPECT_EQ(RootBuilder().root(), empty_root());
}

TEST(MerkleTest, RootsMatchCertificateTransparencyReferenceVectors) {
  // The eight leaves and roots of the Certificate Transparency test suite.
  const Data data = {"",
                     "\x00",
                     "\x10",
                     "\x20\x21",
                     "\x30\x31",
                     "\x40\x41\x42\x43",
                     "\x50\x51\x52\x53\x54\x55\x56\x57",
                     "\x60\x61\x62\x63\x64\x65\x66\x67\x68\x69\x6a\x6b\x6c\x6d\x6e\x6f"};
  Data fixed = data;
  fixed[1] = Bytes(1, '\x00');  // "\x00" as a C string literal is empty
  const char* const roots[] = {"6e340b9cffb37a989ca544e6bb780a2c78901d3fb33738768511a30617afa01d",
                               "fac54203e7cc696cf0dfcb42c92a1d9dbaf70ad9e621f4bd8d98662f00e3c125",
                               "aeb6bcfe274b70a14fb067a5e5578264db0fa9b51af5e0ba159158f329e06e77",
                               "d37ee418976dd95753c1c73862b9398fa2a2cf9b4ff0fdfe8b30cd95209614b7",
                               "4e3bbb1f7b478dcfe71fb631631519a3bca12c9aefca1612bfce4c13a86264d4",
                               "76e67dadbcdf1e10e1b74ddc608abd2f98dfb16fbce75277b5232a127f2087ef",
                               "ddb89be403809e325750d3d263cd78929c2942b7942a34b77e122c9594a74c8c",
                               "5dc9da79a70659a9ad559cb701ded9a2ab9d823aad2f4960cfe370eff4604328"};
  for (std::size_t n = 1; n <= 8; ++n) {
    const Data prefix = slice(fixed, 0, n);
    EXPECT_EQ(to_hex(root(leaf_hashes(prefix))), roots[n - 1]) << "size " << n;
    EXPECT_EQ(to_hex(as_hash(naive_mth(prefix))), roots[n - 1]) << "naive, size " << n;
  }
}

TEST(MerkleTest, RootBuilderMatchesTheRecursiveDefinitionAtEverySize) {
  const Data data = make_data(kMaxSize);
  RootBuilder builder;
  for (std::size_t n = 1; n <= kMaxSize; ++n) {
    builder.add(leaf_hash(data[n - 1]));
    ASSERT_EQ(builder.size(), n);
    EXPECT_EQ(builder.root(), as_hash(naive_mth(slice(data, 0, n)))) << "size " << n;
  }
}

TEST(MerkleTest, InclusionProofsEqualRfcPathForEverySizeAndIndex) {
  const Data data = make_data(kMaxSize);
  for (std::size_t n = 1; n <= kMaxSize; ++n) {
    const Data d = slice(data, 0, n);
    const std::vector<Hash> leaves = leaf_hashes(d);
    for (std::size_t m = 0; m < n; ++m) {
      EXPECT_EQ(inclusion_proof(m, leaves), as_hashes(naive_path(m, d)))
          << "index " << m << " of size " << n;
    }
  }
}

TEST(MerkleTest, RfcInclusionProofsVerifyAndAlteredOnesDoNot) {
  const Data data = make_data(kMaxSize);
  for (std::size_t n = 1; n <= kMaxSize; ++n) {
    const Data d = slice(data, 0, n);
    const Hash tree_root = as_hash(naive_mth(d));
    for (std::size_t m = 0; m < n; ++m) {
      const std::vector<Hash> proof = as_hashes(naive_path(m, d));
      const Hash leaf = leaf_hash(d[m]);
      EXPECT_TRUE(verify_inclusion(m, n, leaf, proof, tree_root)) << m << " of " << n;
      EXPECT_FALSE(verify_inclusion(m, n, flipped(leaf), proof, tree_root));
      EXPECT_FALSE(verify_inclusion(m, n, leaf, proof, flipped(tree_root)));
      EXPECT_FALSE(verify_inclusion(n, n, leaf, proof, tree_root)) << "index out of range";
      for (std::size_t i = 0; i < proof.size(); ++i) {
        std::vector<Hash> altered = proof;
        altered[i] = flipped(altered[i]);
        EXPECT_FALSE(verify_inclusion(m, n, leaf, altered, tree_root))
            << "element " << i << " altered, index " << m << " of " << n;
      }
      if (!proof.empty()) {
        std::vector<Hash> shortened(proof.begin(), proof.end() - 1);
        EXPECT_FALSE(verify_inclusion(m, n, leaf, shortened, tree_root));
      }
      std::vector<Hash> lengthened = proof;
      lengthened.push_back(tree_root);
      EXPECT_FALSE(verify_inclusion(m, n, leaf, lengthened, tree_root));
      for (std::size_t other = 0; other < n; ++other) {
        if (other == m) continue;
        EXPECT_FALSE(verify_inclusion(other, n, leaf, proof, tree_root))
            << "proof of " << m << " accepted for index " << other << " of " << n;
      }
    }
  }
}

TEST(MerkleTest, ConsistencyProofsEqualRfcProofForEveryPairOfSizes) {
  const Data data = make_data(kMaxSize);
  for (std::size_t n = 1; n <= kMaxSize; ++n) {
    const Data d = slice(data, 0, n);
    const std::vector<Hash> leaves = leaf_hashes(d);
    for (std::size_t m = 1; m <= n; ++m) {
      EXPECT_EQ(consistency_proof(m, leaves), as_hashes(naive_proof(m, d)))
          << "from " << m << " to " << n;
    }
  }
}

TEST(MerkleTest, RfcConsistencyProofsVerifyAndAlteredOnesDoNot) {
  const Data data = make_data(kMaxSize);
  std::vector<Hash> roots;  // roots[s] is MTH of the first s leaves
  for (std::size_t s = 0; s <= kMaxSize; ++s)
    roots.push_back(as_hash(naive_mth(slice(data, 0, s))));
  for (std::size_t n = 1; n <= kMaxSize; ++n) {
    const Data d = slice(data, 0, n);
    for (std::size_t m = 1; m <= n; ++m) {
      const std::vector<Hash> proof = as_hashes(naive_proof(m, d));
      EXPECT_TRUE(verify_consistency(m, n, roots[m], roots[n], proof)) << m << " to " << n;
      EXPECT_FALSE(verify_consistency(m, n, flipped(roots[m]), roots[n], proof));
      EXPECT_FALSE(verify_consistency(m, n, roots[m], flipped(roots[n]), proof));
      if (m > 1) {
        EXPECT_FALSE(verify_consistency(m, n, roots[m - 1], roots[n], proof));
      }
      if (m < n) {
        EXPECT_FALSE(verify_consistency(n, m, roots[n], roots[m], proof));
      }
      for (std::size_t i = 0; i < proof.size(); ++i) {
        std::vector<Hash> altered = proof;
        altered[i] = flipped(altered[i]);
        EXPECT_FALSE(verify_consistency(m, n, roots[m], roots[n], altered))
            << "element " << i << " altered, " << m << " to " << n;
      }
      std::vector<Hash> lengthened = proof;
      lengthened.push_back(roots[n]);
      EXPECT_FALSE(verify_consistency(m, n, roots[m], roots[n], lengthened));
    }
  }
}

TEST(MerkleTest, EmptyOldTreeIsConsistentOnlyThroughTheEmptyRoot) {
  const std::vector<Hash> leaves = leaf_hashes(make_data(5));
  EXPECT_TRUE(consistency_proof(0, leaves).empty());
  EXPECT_TRUE(verify_consistency(0, 5, empty_root(), root(leaves), {}));
  EXPECT_FALSE(verify_consistency(0, 5, root(leaves), root(leaves), {}));
}

}  // namespace
}  // namespace proofline::ledger::merkle
