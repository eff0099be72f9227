// Every way someone with write access to the file can alter the ledger is found
// by Verify, which names the first bad entry (or the head that no longer matches).
// Modelled on LevelDB's corruption_test: build a good ledger, damage it from
// outside the library, reopen it, check the diagnosis.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

#include "src/ledger/ledger.h"
#include "src/ledger/merkle.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using testing::raw_sql;
using testing::TempDir;

constexpr std::uint64_t kEntries = 20;
constexpr std::uint64_t kPublishedAt = 10;  // a head of size 10, then a tree_head entry at seq 10

class CorruptionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.file("proofline.db");
    auto ledger = testing::open_ledger(path_);
    ASSERT_TRUE(ledger);
    for (std::uint64_t i = 0; i < kPublishedAt; ++i) {
      ASSERT_LEDGER_OK(
          ledger->append(testing::verdict("c" + std::to_string(i % 3), int(i)), nullptr));
    }
    TreeHead published;
    ASSERT_LEDGER_OK(ledger->publish_head(&published));
    for (std::uint64_t i = kPublishedAt + 1; i < kEntries; ++i) {
      ASSERT_LEDGER_OK(
          ledger->append(testing::verdict("c" + std::to_string(i % 3), int(i)), nullptr));
    }
    ASSERT_LEDGER_OK(ledger->current_head(&final_head_));
    ASSERT_EQ(final_head_.size, kEntries);
  }

  VerifyReport verify(const std::optional<TreeHead>& expected = std::nullopt) {
    auto ledger = testing::open_reader(path_);
    if (!ledger) return VerifyReport{Status::io_error("cannot open"), 0, 0, {}};
    return ledger->verify(expected);
  }

  void expect_bad_entry(const VerifyReport& report, std::uint64_t seq, const std::string& why) {
    EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
    EXPECT_EQ(report.status.bad_seq(), std::optional<std::uint64_t>(seq))
        << report.status.to_string();
    const std::string& message = report.status.message();
    EXPECT_EQ(message.rfind(path_ + ": entry " + std::to_string(seq), 0), 0u) << message;
    EXPECT_NE(message.find(why), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  }

  // Rewrites the byte `offset` past the first `marker` in the file, bypassing SQLite.
  void edit_file(const std::string& marker, std::size_t offset, char byte) {
    std::string bytes;
    {
      std::ifstream in(path_, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::size_t at = bytes.find(marker);
    ASSERT_NE(at, std::string::npos) << marker;
    bytes[at + offset] = byte;
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out << bytes;
  }

  // A row with a correct leaf hash, as an attacker who knows the format would write.
  std::string forged_row(std::uint64_t seq, const std::string& payload) {
    const std::string time = "2026-01-01T00:00:00.000000Z";
    const Hash leaf = merkle::leaf_hash(entry_bytes(seq, EntryKind::kVerdict, "c0", time, payload));
    return "(" + std::to_string(seq) + ", 'verdict', 'c0', '" + time + "', '" + payload + "', X'" +
           to_hex(leaf) + "')";
  }

  TempDir dir_{/*prefer_memory=*/true};
  std::string path_;
  TreeHead final_head_;
};

TEST_F(CorruptionTest, IntactLedgerVerifiesAndReportsItsHead) {
  const VerifyReport report = verify(final_head_);
  ASSERT_TRUE(report.status.ok()) << report.status.to_string();
  EXPECT_EQ(report.entries_checked, kEntries);
  EXPECT_EQ(report.heads_checked, 3u);  // the stored head, its tree_head entry, the given head
  EXPECT_EQ(report.head.size, kEntries);
  EXPECT_EQ(report.head.root, final_head_.root);
}

TEST_F(CorruptionTest, PayloadBytesEditedInTheFileAreNamed) {
  // Bypass SQLite entirely: change one digit of entry 13's marker in the file.
  edit_file("m100013", 6, '7');
  expect_bad_entry(verify(), 13, "leaf hash does not match its contents");
}

// An entry larger than verify's per-block arena is rechecked on the reading thread.
TEST_F(CorruptionTest, BytesEditedInALargePayloadAreNamed) {
  {
    auto ledger = testing::open_ledger(path_);
    NewEntry large = testing::verdict("c0", 1);
    large.payload["log"] = std::string(300000, 'x') + "big-marker-4242" + std::string(1000, 'y');
    ASSERT_LEDGER_OK(ledger->append(large, nullptr));
  }
  ASSERT_LEDGER_OK(verify().status);
  edit_file("big-marker-4242", 11, '7');
  expect_bad_entry(verify(), kEntries, "leaf hash does not match its contents");
}

TEST_F(CorruptionTest, PayloadEditedAfterDroppingTheTriggersIsNamed) {
  ASSERT_EQ(raw_sql(path_, std::string(testing::kDropTriggers) +
                               "UPDATE entries SET payload = replace(payload, 'refuted', "
                               "'confirmed') WHERE seq = 4"),
            "");
  expect_bad_entry(verify(), 4, "leaf hash does not match its contents");
}

TEST_F(CorruptionTest, EditedLeafHashIsNamed) {
  ASSERT_EQ(raw_sql(path_, std::string(testing::kDropTriggers) +
                               "UPDATE entries SET leaf_hash = zeroblob(32) WHERE seq = 5"),
            "");
  expect_bad_entry(verify(), 5, "leaf hash does not match its contents");
}

TEST_F(CorruptionTest, EditedTimeIsNamed) {
  ASSERT_EQ(raw_sql(path_, std::string(testing::kDropTriggers) +
                               "UPDATE entries SET time = '2020-01-01T00:00:00.000000Z' "
                               "WHERE seq = 2"),
            "");
  expect_bad_entry(verify(), 2, "leaf hash does not match its contents");
}

TEST_F(CorruptionTest, UnknownKindIsNamed) {
  ASSERT_EQ(raw_sql(path_, std::string(testing::kDropTriggers) +
                               "UPDATE entries SET kind = 'retraction' WHERE seq = 8"),
            "");
  expect_bad_entry(verify(), 8, "unknown kind 'retraction'");
}

TEST_F(CorruptionTest, DeletedEntryIsNamed) {
  ASSERT_EQ(
      raw_sql(path_, std::string(testing::kDropTriggers) + "DELETE FROM entries WHERE seq = 7"),
      "");
  expect_bad_entry(verify(), 7, "is missing");
}

TEST_F(CorruptionTest, DeletedLastEntryIsNamedAgainstAHeadTheReaderKept) {
  ASSERT_EQ(
      raw_sql(path_, std::string(testing::kDropTriggers) + "DELETE FROM entries WHERE seq = 19"),
      "");
  const VerifyReport report = verify(final_head_);
  EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
  EXPECT_EQ(report.status.bad_seq(), std::optional<std::uint64_t>(19));
  EXPECT_NE(report.status.message().find("the given head 20:" + to_hex(final_head_.root)),
            std::string::npos)
      << report.status.message();
}

TEST_F(CorruptionTest, SwappedEntriesAreNamedAtTheFirst) {
  // Exchange every stored field of entries 3 and 4, hashes included.
  ASSERT_EQ(raw_sql(path_, std::string(testing::kDropTriggers) +
                               "UPDATE entries SET seq = 1000 WHERE seq = 3;"
                               "UPDATE entries SET seq = 3 WHERE seq = 4;"
                               "UPDATE entries SET seq = 4 WHERE seq = 1000;"),
            "");
  expect_bad_entry(verify(), 3, "leaf hash does not match its contents");
}

TEST_F(CorruptionTest, EntryInsertedInTheMiddleIsNamed) {
  // Shift entries 6.. up by one and put a well-formed forged entry at 6.
  ASSERT_EQ(
      raw_sql(path_,
              std::string(testing::kDropTriggers) +
                  "UPDATE entries SET seq = seq + 1000 WHERE seq >= 6;"
                  "UPDATE entries SET seq = seq - 999 WHERE seq >= 1000;"
                  "INSERT INTO entries (seq, kind, claim_id, time, payload, leaf_hash) VALUES " +
                  forged_row(6, R"({"verdict":"confirmed"})")),
      "");
  expect_bad_entry(verify(), 7, "leaf hash does not match its contents");
}

TEST_F(CorruptionTest, ForgedEntryBehindAGapIsNamedAtTheGap) {
  ASSERT_EQ(
      raw_sql(path_, "INSERT INTO entries (seq, kind, claim_id, time, payload, leaf_hash) VALUES " +
                         forged_row(25, "{}")),
      "");
  expect_bad_entry(verify(), kEntries, "is missing");
}

TEST_F(CorruptionTest, ConsistentlyRehashedEditIsCaughtByTheStoredHead) {
  // The attacker edits entry 2 and recomputes its leaf hash: every leaf checks
  // out, but the head stored at size 10 no longer matches.
  ASSERT_EQ(
      raw_sql(path_,
              std::string(testing::kDropTriggers) + "DELETE FROM entries WHERE seq = 2;" +
                  "INSERT INTO entries (seq, kind, claim_id, time, payload, leaf_hash) VALUES " +
                  forged_row(2, "{}")),
      "");
  const VerifyReport report = verify();
  EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
  EXPECT_NE(report.status.message().find("stored head 10:"), std::string::npos)
      << report.status.message();
}

TEST_F(CorruptionTest, ConsistentlyRehashedEditAfterTheLastHeadIsCaughtByTheClaimsMapAndAKeptHead) {
  // A careful attacker also puts the triggers back afterwards.
  const std::string triggers = testing::raw_query(
      path_, "SELECT group_concat(sql, ';') FROM sqlite_master WHERE type = 'trigger'");
  ASSERT_EQ(
      raw_sql(path_,
              std::string(testing::kDropTriggers) + "DELETE FROM entries WHERE seq = 15;" +
                  "INSERT INTO entries (seq, kind, claim_id, time, payload, leaf_hash) VALUES " +
                  forged_row(15, "{}")),
      "");
  // The stored subtree hash of entries 0..15 now differs from theirs; verify says so.
  EXPECT_NE(verify().status.message().find("stored subtree hash (height 4, entries 0..15) does "
                                           "not match the entries"),
            std::string::npos)
      << verify().status.message();
  // So the attacker rewrites it too, from the leaf hashes now stored.
  std::vector<Hash> leaves;
  ASSERT_LEDGER_OK(testing::open_reader(path_)->for_each([&leaves](const Entry& entry) {
    leaves.push_back(entry.leaf_hash);
    return leaves.size() < 16;
  }));
  ASSERT_EQ(raw_sql(path_, "DELETE FROM tree_nodes; INSERT INTO tree_nodes VALUES (4, 0, X'" +
                               to_hex(merkle::root(leaves)) + "');" + triggers),
            "");
  // The tree alone no longer tells; the claims map root the last leaf carries
  // (entry 19, unedited) does: entry 15's claim no longer folds to its record.
  const VerifyReport without_head = verify();
  EXPECT_TRUE(without_head.status.is_corruption()) << without_head.status.to_string();
  EXPECT_NE(without_head.status.message().find("carries the claims map root"), std::string::npos)
      << without_head.status.message();
  const VerifyReport report = verify(final_head_);
  EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
  EXPECT_NE(report.status.message().find("the given head 20:"), std::string::npos)
      << report.status.message();
}

TEST_F(CorruptionTest, EditedStoredHeadIsNamed) {
  ASSERT_EQ(raw_sql(path_, std::string(testing::kDropTriggers) +
                               "UPDATE tree_heads SET root = zeroblob(32) WHERE size = 10"),
            "");
  const VerifyReport report = verify();
  EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
  EXPECT_NE(report.status.message().find(path_ + ": stored head 10:" + std::string(64, '0')),
            std::string::npos)
      << report.status.message();
}

TEST_F(CorruptionTest, DeletedEntriesBelowAStoredHeadAreNamed) {
  ASSERT_EQ(
      raw_sql(path_, std::string(testing::kDropTriggers) + "DELETE FROM entries WHERE seq >= 5"),
      "");
  const VerifyReport report = verify();
  EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
  EXPECT_EQ(report.status.bad_seq(), std::optional<std::uint64_t>(5));
  EXPECT_NE(report.status.message().find("stored head 10:"), std::string::npos)
      << report.status.message();
}

TEST_F(CorruptionTest, DroppedTriggersAloneAreReported) {
  ASSERT_EQ(raw_sql(path_, testing::kDropTriggers), "");
  const VerifyReport report = verify();
  EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
  EXPECT_NE(report.status.message().find("trigger"), std::string::npos) << report.status.message();
}

TEST_F(CorruptionTest, TruncatedFileIsReportedAsDamaged) {
  // Enough entries that the table spans many pages, then cut the file in half.
  {
    auto ledger = testing::open_ledger(path_);
    std::vector<NewEntry> batch;
    for (int i = 0; i < 400; ++i) batch.push_back(testing::verdict("bulk", i));
    ASSERT_LEDGER_OK(ledger->append_batch(batch, nullptr));
  }
  const auto size = std::filesystem::file_size(path_);
  ASSERT_EQ(::truncate(path_.c_str(), static_cast<off_t>(size / 2)), 0);
  std::unique_ptr<Ledger> ledger;
  Options options;
  options.read_only = true;
  options.create_if_missing = false;
  Status status = Ledger::open(path_, options, &ledger);
  if (status.ok()) status = ledger->verify().status;
  EXPECT_TRUE(status.is_corruption()) << status.to_string();
  EXPECT_EQ(status.message().rfind(path_ + ": ", 0), 0u) << status.message();
}

}  // namespace
}  // namespace proofline::ledger
