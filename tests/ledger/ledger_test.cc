// The ledger's contract (ledger.h): appends, reads, heads and proofs, each
// checked against an independent computation of what the RFC 6962 tree must be.
#include "src/ledger/ledger.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <regex>

#include "src/ledger/merkle.h"
#include "src/ledger/signing.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using testing::open_ledger;
using testing::TempDir;
using testing::verdict;

// Leaf hashes recomputed from what ForEach returns, without entry_bytes().
std::vector<Hash> independent_leaves(Ledger& ledger) {
  std::vector<Hash> leaves;
  const Status status = ledger.for_each([&](const Entry& entry) {
    leaves.push_back(testing::independent_leaf_hash(entry.seq, to_string(entry.kind),
                                                    entry.claim_id, entry.time, entry.payload,
                                                    entry.claims_map));
    return true;
  });
  EXPECT_TRUE(status.ok()) << status.to_string();
  return leaves;
}

TEST(LedgerTest, AppendAssignsConsecutiveSequenceNumbersFromZero) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  for (std::uint64_t i = 0; i < 5; ++i) {
    std::uint64_t seq = 99;
    ASSERT_LEDGER_OK(ledger->append(verdict("c1", static_cast<int>(i)), &seq));
    EXPECT_EQ(seq, i);
  }
  std::vector<std::uint64_t> seqs;
  ASSERT_LEDGER_OK(ledger->append_batch({verdict("c2", 1), verdict("c2", 2)}, &seqs));
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{5, 6}));
  std::uint64_t size = 0;
  ASSERT_LEDGER_OK(ledger->size(&size));
  EXPECT_EQ(size, 7u);
}

TEST(LedgerTest, ReopenedLedgerContinuesTheSequence) {
  TempDir dir(/*prefer_memory=*/true);
  {
    auto ledger = open_ledger(dir.file("l.db"));
    ASSERT_LEDGER_OK(ledger->append_batch({verdict("c", 0), verdict("c", 1)}, nullptr));
  }
  auto ledger = open_ledger(dir.file("l.db"));
  std::uint64_t seq = 0;
  ASSERT_LEDGER_OK(ledger->append(verdict("c", 2), &seq));
  EXPECT_EQ(seq, 2u);
}

TEST(LedgerTest, PayloadIsStoredInCanonicalForm) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  NewEntry entry;
  // A verdict: a claim entry must carry its id and version (schema.sql's trigger).
  entry.kind = EntryKind::kVerdict;
  entry.claim_id = "claim-α";
  entry.payload = nlohmann::json::parse(R"({"z": [1, 2.5, "x"], "a": {"y": true, "b": null}})");
  std::uint64_t seq = 0;
  ASSERT_LEDGER_OK(ledger->append(entry, &seq));
  Entry stored;
  ASSERT_LEDGER_OK(ledger->get(seq, &stored));
  EXPECT_EQ(stored.payload, R"({"a":{"b":null,"y":true},"z":[1,2.5,"x"]})");
  EXPECT_EQ(stored.kind, EntryKind::kVerdict);
  EXPECT_EQ(stored.claim_id, "claim-α");
  EXPECT_EQ(stored.payload_json(), entry.payload);
}

TEST(LedgerTest, TimeIsUtcIso8601WithMicroseconds) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  ASSERT_LEDGER_OK(ledger->append(verdict("c", 0), nullptr));
  Entry stored;
  ASSERT_LEDGER_OK(ledger->get(0, &stored));
  EXPECT_TRUE(
      std::regex_match(stored.time, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{6}Z)")))
      << stored.time;
}

TEST(LedgerTest, EntryBytesAreTheCanonicalJsonOfTheEntryWithItsPayloadHash) {
  const nlohmann::json payloads[] = {nlohmann::json::object(),
                                     {{"b", 1}, {"a", "\"quoted\"\n"}},
                                     {{"x", 1e-300}, {"y", -0.0}},
                                     nlohmann::json::array({1, "two", nullptr})};
  for (const nlohmann::json& payload : payloads) {
    const std::string canonical = canonical_json(payload);
    const nlohmann::json whole = {{"seq", 42},
                                  {"kind", "claim_amended"},
                                  {"claim_id", "c\"1\\"},
                                  {"time", "2026-01-01T00:00:00.000001Z"},
                                  {"payload_sha256", sha256_hex(canonical)}};
    EXPECT_EQ(entry_bytes(42, EntryKind::kClaimAmended, "c\"1\\", "2026-01-01T00:00:00.000001Z",
                          canonical),
              canonical_json(whole));
  }
}

TEST(LedgerTest, StoredLeafHashIsSha256OfZeroByteAndTheEntry) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  ASSERT_LEDGER_OK(ledger->append_batch({verdict("c", 0), verdict("d", 1)}, nullptr));
  ASSERT_LEDGER_OK(ledger->for_each([](const Entry& entry) {
    EXPECT_EQ(entry.leaf_hash,
              testing::independent_leaf_hash(entry.seq, to_string(entry.kind), entry.claim_id,
                                             entry.time, entry.payload, entry.claims_map));
    return true;
  }));
}

TEST(LedgerTest, EmptyLedgerHeadIsTheEmptyRoot) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  TreeHead head;
  ASSERT_LEDGER_OK(ledger->current_head(&head));
  EXPECT_EQ(head.size, 0u);
  EXPECT_EQ(to_hex(head.root), sha256_hex(""));
}

TEST(LedgerTest, CurrentHeadIsTheRfc6962RootOfTheEntries) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  for (int i = 0; i < 11; ++i) ASSERT_LEDGER_OK(ledger->append(verdict("c", i), nullptr));
  TreeHead head;
  ASSERT_LEDGER_OK(ledger->current_head(&head));
  const std::vector<Hash> leaves = independent_leaves(*ledger);
  EXPECT_EQ(head.size, 11u);
  EXPECT_EQ(head.root, merkle::root(leaves));
}

TEST(LedgerTest, PublishHeadStoresTheHeadAndAppendsATreeHeadEntry) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  for (int i = 0; i < 3; ++i) ASSERT_LEDGER_OK(ledger->append(verdict("c", i), nullptr));
  TreeHead published;
  ASSERT_LEDGER_OK(ledger->publish_head(&published));
  EXPECT_EQ(published.size, 3u);
  std::vector<Hash> leaves = independent_leaves(*ledger);
  EXPECT_EQ(published.root, merkle::root(leaves.data(), 3));
  std::vector<TreeHead> stored;
  ASSERT_LEDGER_OK(ledger->stored_heads(&stored));
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].root, published.root);
  Entry entry;
  ASSERT_LEDGER_OK(ledger->get(3, &entry));
  EXPECT_EQ(entry.kind, EntryKind::kTreeHead);
  EXPECT_EQ(entry.payload_json(), (nlohmann::json{{"size", 3}, {"root", to_hex(published.root)}}));
}

TEST(LedgerTest, EveryInclusionProofVerifiesAgainstTheCurrentHead) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  for (int i = 0; i < 13; ++i) ASSERT_LEDGER_OK(ledger->append(verdict("c", i), nullptr));
  TreeHead head;
  ASSERT_LEDGER_OK(ledger->current_head(&head));
  const std::vector<Hash> leaves = independent_leaves(*ledger);
  for (std::uint64_t index = 0; index < head.size; ++index) {
    std::vector<Hash> proof;
    ASSERT_LEDGER_OK(ledger->inclusion_proof(index, head.size, &proof));
    EXPECT_TRUE(merkle::verify_inclusion(index, head.size, leaves[index], proof, head.root))
        << index;
  }
  std::vector<Hash> proof;
  EXPECT_TRUE(ledger->inclusion_proof(13, 13, &proof).is_invalid_argument());
  EXPECT_TRUE(ledger->inclusion_proof(0, 14, &proof).is_invalid_argument());
}

TEST(LedgerTest, ConsistencyProofLinksAnOldPublishedHeadToTheCurrentOne) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  for (int i = 0; i < 6; ++i) ASSERT_LEDGER_OK(ledger->append(verdict("c", i), nullptr));
  TreeHead old_head;
  ASSERT_LEDGER_OK(ledger->publish_head(&old_head));
  for (int i = 0; i < 9; ++i) ASSERT_LEDGER_OK(ledger->append(verdict("d", i), nullptr));
  TreeHead new_head;
  ASSERT_LEDGER_OK(ledger->current_head(&new_head));
  std::vector<Hash> proof;
  ASSERT_LEDGER_OK(ledger->consistency_proof(old_head.size, new_head.size, &proof));
  EXPECT_TRUE(merkle::verify_consistency(old_head.size, new_head.size, old_head.root, new_head.root,
                                         proof));
  EXPECT_TRUE(ledger->consistency_proof(5, 4, &proof).is_invalid_argument());
}

// A verdict of a job: one with an inputs_key.
NewEntry job_verdict(const std::string& claim_id, int index, const char* verdict_name) {
  NewEntry entry = verdict(claim_id, index);
  entry.payload["claim_version"] = 1;
  entry.payload["inputs_key"] = "key-" + std::to_string(index);
  entry.payload["verdict"] = verdict_name;
  return entry;
}

TEST(LedgerTest, ForEachFiltersByClaimAndStopsWhenAsked) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  ASSERT_LEDGER_OK(
      ledger->append_batch({job_verdict("a", 0, "CONFIRMED"),
                            job_verdict("b", 1, "CONFIRMED"),
                            job_verdict("a", 2, "ERROR"),
                            job_verdict("b", 3, "REFUTED"),
                            {EntryKind::kClaimRegistered, "a", {{"id", "a"}, {"version", 1}}}},
                           nullptr));
  std::vector<std::uint64_t> seen;
  ASSERT_LEDGER_OK(ledger->for_each(
      [&](const Entry& entry) {
        seen.push_back(entry.seq);
        return true;
      },
      std::string("a")));
  EXPECT_EQ(seen, (std::vector<std::uint64_t>{0, 2, 4}));
  seen.clear();
  ASSERT_LEDGER_OK(ledger->for_each([&](const Entry& entry) {
    seen.push_back(entry.seq);
    return seen.size() < 2;
  }));
  EXPECT_EQ(seen, (std::vector<std::uint64_t>{0, 1}));
}

// Schema 4's claim index holds every entry of a claim, keyed or not (schema 3's
// left out verdicts without an inputs_key: tests/ledger/schema3_fixture_test.cc).
TEST(LedgerTest, ForEachOfAClaimThroughTheIndexFindsEveryEntryOfTheClaim) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  ASSERT_LEDGER_OK(
      ledger->append_batch({verdict("a", 0), job_verdict("a", 1, "CONFIRMED"), verdict("b", 2),
                            job_verdict("a", 3, "ERROR"), verdict("a", 4)},
                           nullptr));
  // Under a key, and in another claim under the same key.
  NewEntry keyed = job_verdict("a", 5, "CONFIRMED");
  keyed.unique_key = UniqueKey{"k"};
  NewEntry other = job_verdict("b", 6, "CONFIRMED");
  other.unique_key = UniqueKey{"k"};
  ASSERT_LEDGER_OK(ledger->append_batch({keyed, other}, nullptr));
  const auto seqs = [&](ClaimEntries which) {
    std::vector<std::uint64_t> seen;
    EXPECT_TRUE(ledger
                    ->for_each(
                        [&](const Entry& entry) {
                          seen.push_back(entry.seq);
                          return true;
                        },
                        std::string("a"), which)
                    .ok());
    return seen;
  };
  EXPECT_EQ(seqs(ClaimEntries::kClaimAndJobs), (std::vector<std::uint64_t>{0, 1, 3, 4, 5}));
  EXPECT_EQ(seqs(ClaimEntries::kAll), (std::vector<std::uint64_t>{0, 1, 3, 4, 5}));
}

TEST(LedgerTest, BatchWithANonFinitePayloadStoresNothing) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  std::vector<NewEntry> batch = {verdict("c", 0), verdict("c", 1), verdict("c", 2)};
  batch[2].payload["value"] = std::nan("");
  const Status status = ledger->append_batch(batch, nullptr);
  EXPECT_TRUE(status.is_invalid_argument()) << status.to_string();
  EXPECT_NE(status.message().find("entry 2 of the batch"), std::string::npos) << status.message();
  std::uint64_t size = 1;
  ASSERT_LEDGER_OK(ledger->size(&size));
  EXPECT_EQ(size, 0u);
}

TEST(LedgerTest, TreeHeadEntriesCannotBeAppendedDirectly) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  NewEntry entry;
  entry.kind = EntryKind::kTreeHead;
  entry.payload = {{"size", 0}, {"root", sha256_hex("")}};
  EXPECT_TRUE(ledger->append(entry, nullptr).is_invalid_argument());
}

TEST(LedgerTest, GetOfAnAbsentEntryIsNotFound) {
  TempDir dir(/*prefer_memory=*/true);
  auto ledger = open_ledger(dir.file("l.db"));
  Entry entry;
  EXPECT_TRUE(ledger->get(0, &entry).is_not_found());
}

TEST(LedgerTest, TriggersRefuseUpdateAndDeleteOfEntriesAndHeads) {
  TempDir dir(/*prefer_memory=*/true);
  const std::string path = dir.file("l.db");
  {
    auto ledger = open_ledger(path);
    ASSERT_LEDGER_OK(ledger->append(verdict("c", 0), nullptr));
    TreeHead head;
    ASSERT_LEDGER_OK(ledger->publish_head(&head));
  }
  EXPECT_NE(
      testing::raw_sql(path, "UPDATE entries SET payload = '{}' WHERE seq = 0").find("append-only"),
      std::string::npos);
  EXPECT_NE(testing::raw_sql(path, "DELETE FROM entries WHERE seq = 0").find("append-only"),
            std::string::npos);
  EXPECT_NE(testing::raw_sql(path, "UPDATE tree_heads SET size = 5").find("append-only"),
            std::string::npos);
  EXPECT_NE(testing::raw_sql(path, "DELETE FROM tree_heads").find("append-only"),
            std::string::npos);
  EXPECT_EQ(testing::raw_query(path, "SELECT count(*) FROM entries"), "2");
}

TEST(LedgerTest, JournalIsWalAndTheFileCarriesTheApplicationId) {
  TempDir dir(/*prefer_memory=*/true);
  const std::string path = dir.file("l.db");
  open_ledger(path);
  EXPECT_EQ(testing::raw_query(path, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(testing::raw_query(path, "PRAGMA application_id"), std::to_string(0x50524F46));
  EXPECT_EQ(testing::raw_query(path, "SELECT value FROM meta WHERE key = 'schema_version'"),
            std::to_string(Ledger::kSchemaVersion));
}

TEST(LedgerTest, SigningKeyIsTheFlagThenTheEnvironmentsValueThenBesideTheLedger) {
  // The library reads no environment: the value given is what main() read.
  ::setenv("PROOFLINE_KEY", "/tmp/ignored.key", 1);
  EXPECT_EQ(key_path_for("/l/p.db", "", ""), "/l/p.db.key");
  EXPECT_EQ(key_path_for("/l/p.db", "", "/k/env.key"), "/k/env.key");
  EXPECT_EQ(key_path_for("/l/p.db", "/k/flag.key", "/k/env.key"), "/k/flag.key");
  ::unsetenv("PROOFLINE_KEY");
}

}  // namespace
}  // namespace proofline::ledger
