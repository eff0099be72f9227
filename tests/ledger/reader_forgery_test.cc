// Readers check what they read against the signed root (issue 21 §2): a
// co-researcher without the key rewrites a verdict's payload together with its
// leaf hash, and possibly every stored subtree and head, but cannot re-sign the
// checkpoint. Each attack runs the real proofline program on a ledger it wrote,
// the forgery made with plain SQLite, and no further append by the signer.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>
#include <vector>

#include "src/ledger/merkle.h"
#include "src/ledger/subtrees.h"
#include "tests/cli/cli_run.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

// The bytes of `text` in hexadecimal, for an SQL blob literal.
std::string to_hex_bytes(const std::string& text) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string hex;
  for (unsigned char c : text) {
    hex += kDigits[c >> 4];
    hex += kDigits[c & 0xf];
  }
  return hex;
}

using cli_test::write_agent;
using cli_test::write_claim;
using testing::CommandResult;
using testing::raw_query;
using testing::raw_sql;
using testing::TempDir;

// Eight claims registered in one batch (entries 0..7), then one verdict each
// (entries 8..15, each signed by its own checkpoint: one job at a time, since jobs
// that finish together share one group commit and its checkpoint, and a forgery
// inside a group can be named only as the group's range): the 16th leaf completes the
// stored subtree of height 4, from which the tree's root at 16 is read in O(log n).
class ReaderForgeryTest : public ::testing::Test {
 protected:
  static constexpr int kClaims = 8;

  void SetUp() override {
    write_agent(dir_, "flat.sh", 1.2);  // gain 1.2 < 2: BROKEN
    std::string files;
    for (int i = 0; i < kClaims; ++i) {
      write_claim(dir_, "c" + std::to_string(i), "flat.sh");
      files += " c" + std::to_string(i) + ".json";
    }
    ASSERT_EQ(run("register" + files).status, 0);
    const CommandResult judged = run("run --all -j 1");
    ASSERT_EQ(judged.status, 0) << judged.err;
    ASSERT_EQ(raw_query(db(), "SELECT count(*) FROM entries"), "16");
    ASSERT_EQ(raw_query(db(), "SELECT count(*) FROM tree_nodes WHERE height = 4"), "1");
    seq_ = raw_query(db(), "SELECT seq FROM entries WHERE kind = 'verdict' AND claim_id = 'c3'");
    ASSERT_FALSE(seq_.empty());
    ASSERT_EQ(run("status").status, 0);
  }

  CommandResult run(const std::string& args) {
    return testing::run_proofline(dir_, args, "timeout 60 env -u PROOFLINE_KEY");
  }
  std::string db() const { return dir_.file("proofline.db"); }

  // c3's verdict says CONFIRMED instead of BROKEN, and its leaf hash is recomputed
  // (independently of the ledger's code) so that the leaf check passes.
  void forge_payload_and_leaf() {
    ASSERT_EQ(raw_sql(db(), std::string(testing::kDropTriggers) +
                                "UPDATE entries SET payload = replace(payload, "
                                "'\"verdict\":\"BROKEN\"', '\"verdict\":\"CONFIRMED\"') WHERE seq "
                                "= " +
                                seq_),
              "");
    const std::vector<std::string> row = {
        raw_query(db(), "SELECT kind FROM entries WHERE seq = " + seq_),
        raw_query(db(), "SELECT claim_id FROM entries WHERE seq = " + seq_),
        raw_query(db(), "SELECT time FROM entries WHERE seq = " + seq_),
        raw_query(db(), "SELECT payload FROM entries WHERE seq = " + seq_),
        raw_query(db(), "SELECT hex(claims_map) FROM entries WHERE seq = " + seq_)};
    ASSERT_NE(row[3].find("CONFIRMED"), std::string::npos);
    const Hash leaf = testing::independent_leaf_hash(std::stoull(seq_), row[0], row[1], row[2],
                                                     row[3], testing::claims_map_of_hex(row[4]));
    ASSERT_EQ(
        raw_sql(db(), "UPDATE entries SET leaf_hash = X'" + to_hex(leaf) + "' WHERE seq = " + seq_),
        "");
  }

  // Every stored subtree hash and head recomputed from the (forged) leaves; the
  // signed checkpoints are left as they are (rewriting them needs the key).
  void rebuild_subtrees_and_heads() {
    std::vector<Hash> leaves;
    for (int seq = 0; seq < 16; ++seq) {
      Hash leaf{};
      ASSERT_TRUE(from_hex(raw_query(db(),
                                     "SELECT lower(hex(leaf_hash)) FROM entries WHERE seq "
                                     "= " +
                                         std::to_string(seq)),
                           &leaf));
      leaves.push_back(leaf);
    }
    // The height-4 subtree over leaves 0..15 is their RFC 6962 root.
    const Hash subtree = merkle::root(leaves);
    ASSERT_EQ(raw_sql(db(), "UPDATE tree_nodes SET hash = X'" + to_hex(subtree) +
                                "' WHERE height = 4 AND idx = 0; DELETE FROM tree_heads;"),
              "");
  }

  // Every reader refuses with exit 1 and a message naming the forged entry; none
  // prints the forged verdict; each reads it with --unverified.
  void expect_readers_refuse(const std::string& named) {
    for (const std::string& command :
         {std::string("status"), std::string("show c3"), std::string("status --json"),
          std::string("report -o CLAIMS.md --no-plots"), std::string("diff ledger --from 0"),
          std::string("log"), std::string("log --json"), std::string("log --claim c3")}) {
      const CommandResult refused = run(command);
      EXPECT_EQ(refused.status, 1) << command << "\n" << refused.out << refused.err;
      EXPECT_NE(refused.err.find(named), std::string::npos) << command << ": " << refused.err;
      EXPECT_EQ(refused.out.find("CONFIRMED"), std::string::npos) << command << ": " << refused.out;
      // The log lists entries as it reads them; none may reach stdout before the
      // read has passed its checks.
      if (command.rfind("log", 0) == 0) {
        EXPECT_EQ(refused.out, "") << command;
      }
    }
    const CommandResult listed = run("log --unverified --claim c3");
    EXPECT_EQ(listed.status, 0) << listed.err;
    EXPECT_NE(listed.out.find("CONFIRMED"), std::string::npos) << listed.out;
    const CommandResult unverified = run("status --unverified");
    EXPECT_EQ(unverified.status, 0) << unverified.err;
    EXPECT_NE(unverified.out.find("CONFIRMED"), std::string::npos) << unverified.out;
  }

  TempDir dir_;
  std::string seq_;
};

TEST_F(ReaderForgeryTest, PayloadEditedWithItsLeafHashIsRefusedByEveryReader) {
  forge_payload_and_leaf();
  // The stored subtree still gives the signed root: the cheap check alone passes.
  expect_readers_refuse("entry " + seq_);
  EXPECT_EQ(run("verify").status, 1);
}

TEST_F(ReaderForgeryTest, PayloadLeafSubtreesAndHeadsRewrittenAreRefusedByTheSignedRoot) {
  forge_payload_and_leaf();
  rebuild_subtrees_and_heads();
  for (const std::string& command : {std::string("status"), std::string("show c3"),
                                     std::string("report -o CLAIMS.md --no-plots")}) {
    const CommandResult refused = run(command);
    EXPECT_EQ(refused.status, 1) << command << "\n" << refused.out << refused.err;
    EXPECT_EQ(refused.out.find("CONFIRMED"), std::string::npos) << command << ": " << refused.out;
  }
  EXPECT_EQ(run("verify").status, 1);
}

TEST_F(ReaderForgeryTest, ForgeryWithEveryCheckpointDeletedIsRefusedAsUncovered) {
  forge_payload_and_leaf();
  rebuild_subtrees_and_heads();
  ASSERT_EQ(raw_sql(db(), "DELETE FROM checkpoints"), "");
  for (const std::string& command : {std::string("status"), std::string("show c3"),
                                     std::string("diff ledger --from 0"), std::string("log")}) {
    const CommandResult refused = run(command);
    EXPECT_EQ(refused.status, 1) << command << "\n" << refused.out << refused.err;
    EXPECT_EQ(refused.out.find("CONFIRMED"), std::string::npos) << command << ": " << refused.out;
  }
}

TEST_F(ReaderForgeryTest, AForgedRegistrationReadByDiffClaimIsRefused) {
  // A claim's registration rewritten (document and its hash, then the leaf): the
  // per-claim read of `diff claim` proves the entry's inclusion in the signed tree.
  const std::string seq =
      raw_query(db(),
                "SELECT seq FROM entries WHERE kind = 'claim_registered' AND claim_id = "
                "'c5'");
  // The document edited and its hash recomputed, so the registry's own check of
  // the stored hash passes; then the leaf hash.
  nlohmann::json payload =
      nlohmann::json::parse(raw_query(db(), "SELECT payload FROM entries WHERE seq = " + seq));
  payload["document"]["title"] = "forged";
  payload["hash"] = sha256_hex(canonical_json(payload["document"]));
  const std::string text = canonical_json(payload);
  const std::string hex_text = to_hex_bytes(text);
  ASSERT_EQ(
      raw_sql(db(), std::string(testing::kDropTriggers) + "UPDATE entries SET payload = CAST(X'" +
                        hex_text + "' AS TEXT) WHERE seq = " + seq),
      "");
  ASSERT_EQ(raw_query(db(), "SELECT payload FROM entries WHERE seq = " + seq), text);
  const Hash leaf = testing::independent_leaf_hash(
      std::stoull(seq), "claim_registered", "c5",
      raw_query(db(), "SELECT time FROM entries WHERE seq = " + seq), text,
      testing::claims_map_of_hex(
          raw_query(db(), "SELECT hex(claims_map) FROM entries WHERE seq = " + seq)));
  ASSERT_EQ(
      raw_sql(db(), "UPDATE entries SET leaf_hash = X'" + to_hex(leaf) + "' WHERE seq = " + seq),
      "");
  const CommandResult refused = run("diff claim c5 --from 1 --to 1");
  EXPECT_EQ(refused.status, 1) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("entry " + seq), std::string::npos) << refused.err;
}

}  // namespace
}  // namespace proofline::ledger
