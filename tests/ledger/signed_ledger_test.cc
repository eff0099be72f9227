// Signed checkpoints in the append transaction, and the attacks they catch: a row
// slipped in by another process with a correct leaf hash, a forged checkpoint row,
// and a history rewritten from scratch and re-signed with the same key.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "src/ledger/checkpoint.h"
#include "src/ledger/ledger.h"
#include "src/ledger/merkle.h"
#include "src/ledger/note.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using testing::new_key;
using testing::signed_by;
using testing::TempDir;

// Inserts entry `seq` with a correct leaf hash from another process (sqlite3 CLI),
// as anyone with write access to the file can: no key, no subtree hashes.
void insert_from_another_process(const std::string& path, std::uint64_t seq) {
  const std::string time = "2026-12-16T00:00:00.000000Z";
  const std::string payload = R"({"verdict":"confirmed"})";
  const Hash leaf =
      merkle::leaf_hash(entry_bytes(seq, EntryKind::kVerdict, "slipped", time, payload));
  const std::string sql =
      "INSERT INTO entries (seq, kind, claim_id, time, payload, leaf_hash) VALUES (" +
      std::to_string(seq) + ", 'verdict', 'slipped', '" + time + "', '" + payload + "', X'" +
      to_hex(leaf) + "');";
  const std::string script = path + ".attack.sql";
  std::ofstream(script) << sql;
  const std::string command = "sqlite3 '" + path + "' < '" + script + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
}

TEST(SignedLedgerTest, EveryAppendEndsWithACheckpointOfTheNewTree) {
  TempDir dir(/*prefer_memory=*/true);
  auto key = new_key();
  auto ledger = testing::open_ledger(dir.file("l.db"), signed_by(key));
  for (int batch : {1, 3, 20}) {
    std::vector<NewEntry> entries;
    for (int i = 0; i < batch; ++i) entries.push_back(testing::verdict("c", i));
    ASSERT_LEDGER_OK(ledger->append_batch(entries, nullptr));
    std::vector<StoredCheckpoint> checkpoints;
    ASSERT_LEDGER_OK(ledger->stored_checkpoints(&checkpoints));
    TreeHead head;
    ASSERT_LEDGER_OK(ledger->current_head(&head));
    const StoredCheckpoint& last = checkpoints.back();
    EXPECT_EQ(last.size, head.size);
    SignedCheckpoint parsed;
    ASSERT_LEDGER_OK(parse_signed_checkpoint(last.note, "stored", &parsed));
    ASSERT_LEDGER_OK(check_log_signature(parsed, key->verifier(), "stored"));
    EXPECT_EQ(parsed.body.origin, key->name);
    EXPECT_EQ(parsed.body.size, head.size);
    EXPECT_EQ(parsed.body.root, head.root);
  }
  const VerifyReport report = ledger->verify();
  ASSERT_LEDGER_OK(report.status);
  EXPECT_EQ(report.checkpoints_checked, 3u);
  EXPECT_EQ(report.covered, 24u);
  EXPECT_TRUE(report.signatures_checked);
}

TEST(SignedLedgerTest, RowSlippedInByAnotherProcessIsNamedAndNeverSignedOver) {
  TempDir dir;
  const std::string path = dir.file("l.db");
  auto key = new_key();
  {
    auto ledger = testing::open_ledger(path, signed_by(key));
    for (int i = 0; i < 5; ++i) ASSERT_LEDGER_OK(ledger->append(testing::verdict("c", i), nullptr));
  }
  insert_from_another_process(path, 5);
  auto ledger = testing::open_ledger(path, signed_by(key));
  const VerifyReport report = ledger->verify();
  ASSERT_TRUE(report.status.is_corruption()) << report.status.to_string();
  EXPECT_NE(report.status.message().find("entries 5..5 are not covered by a signed checkpoint"),
            std::string::npos)
      << report.status.message();
  EXPECT_EQ(report.status.bad_seq(), 5u) << report.status.message();
  // The writer refuses to sign over it, and appends nothing.
  const Status appended = ledger->append(testing::verdict("c", 9), nullptr);
  EXPECT_TRUE(appended.is_corruption()) << appended.to_string();
  EXPECT_NE(appended.message().find("entries 5..5 are not covered"), std::string::npos);
  std::uint64_t size = 0;
  ASSERT_LEDGER_OK(ledger->size(&size));
  EXPECT_EQ(size, 6u);
  StoredCheckpoint latest;
  EXPECT_TRUE(ledger->check_latest_checkpoint(&latest).is_corruption());
}

TEST(SignedLedgerTest, CheckpointRowForgedWithoutTheKeyIsRefused) {
  TempDir dir;
  const std::string path = dir.file("l.db");
  auto key = new_key();
  {
    auto ledger = testing::open_ledger(path, signed_by(key));
    for (int i = 0; i < 3; ++i) ASSERT_LEDGER_OK(ledger->append(testing::verdict("c", i), nullptr));
  }
  insert_from_another_process(path, 3);
  // The attacker covers the row with a checkpoint signed by a key of the same name.
  auto forger = new_key(key->name);
  // The attacker reads the leaves as they are: a checked read refuses the row.
  Options raw;
  raw.check_leaves = false;
  auto reader = testing::open_ledger(path, raw);
  std::vector<Hash> leaves;
  ASSERT_LEDGER_OK(reader->for_each([&](const Entry& entry) {
    leaves.push_back(entry.leaf_hash);
    return true;
  }));
  const std::string forged = sign_checkpoint(*forger, 4, merkle::root(leaves));
  ASSERT_EQ(
      testing::raw_sql(path, "INSERT INTO checkpoints (size, root, note, time) VALUES (4, X'" +
                                 to_hex(merkle::root(leaves)) + "', '" + forged + "', 'now')"),
      "");
  auto ledger = testing::open_ledger(path, signed_by(key));
  const VerifyReport report = ledger->verify();
  EXPECT_TRUE(report.status.is_corruption());
  EXPECT_NE(report.status.message().find("not signed by the key"), std::string::npos)
      << report.status.message();
  EXPECT_TRUE(ledger->append(testing::verdict("c", 9), nullptr).is_corruption());
}

TEST(SignedLedgerTest, HistoryRewrittenAndResignedWithTheSameKeyFailsAgainstAnOldCheckpoint) {
  TempDir dir;
  auto key = new_key();
  SignedCheckpoint published;
  {
    auto ledger = testing::open_ledger(dir.file("l.db"), signed_by(key));
    for (int i = 0; i < 10; ++i)
      ASSERT_LEDGER_OK(ledger->append(testing::verdict("c", i), nullptr));
    StoredCheckpoint checkpoint;
    ASSERT_LEDGER_OK(ledger->sign_checkpoint(&checkpoint));
    ASSERT_LEDGER_OK(parse_signed_checkpoint(checkpoint.note, "old", &published));
  }
  // The key's holder rebuilds the ledger from scratch with entry 4 changed.
  ASSERT_EQ(::unlink(dir.file("l.db").c_str()), 0);
  ::unlink(dir.file("l.db-wal").c_str());
  ::unlink(dir.file("l.db-shm").c_str());
  auto ledger = testing::open_ledger(dir.file("l.db"), signed_by(key));
  for (int i = 0; i < 12; ++i) {
    ASSERT_LEDGER_OK(ledger->append(testing::verdict(i == 4 ? "rewritten" : "c", i), nullptr));
  }
  ASSERT_LEDGER_OK(ledger->verify().status);  // self-consistent and fully signed
  const VerifyReport report =
      ledger->verify(TreeHead{published.body.size, published.body.root, ""});
  ASSERT_TRUE(report.status.is_corruption());
  EXPECT_NE(report.status.message().find("does not match entries 0..10"), std::string::npos)
      << report.status.message();
}

// With a checkpoint per append, verify checks every checkpoint's root but only
// some signatures (docs/design.md, "Verify"): an old checkpoint the log key signed
// over a root the entries do not give is refused whether or not its signature is
// among those checked; one with the entries' root but another key's signature is
// found by --all-signatures (Options::verify_all_signatures).
// Appends `count` verdicts to the ledger at `path`, signed by `key`; `leaves` gets
// the leaf hashes in order.
template <typename Key>
void append_signed(const std::string& path, const Key& key, int count, std::vector<Hash>* leaves) {
  leaves->clear();
  auto ledger = testing::open_ledger(path, signed_by(key));
  for (int i = 0; i < count; ++i) {
    ASSERT_LEDGER_OK(ledger->append(testing::verdict("c", i), nullptr));
  }
  ASSERT_LEDGER_OK(ledger->for_each([&](const Entry& entry) {
    leaves->push_back(entry.leaf_hash);
    return true;
  }));
}

TEST(SignedLedgerTest, VerifyChecksEveryCheckpointsRootAndSamplesTheirSignatures) {
  TempDir dir(/*prefer_memory=*/true);
  const std::string path = dir.file("l.db");
  auto key = new_key();
  constexpr int kAppends = 60;
  std::vector<Hash> leaves;
  append_signed(path, key, kAppends, &leaves);
  auto verify_with = [&](bool all_signatures) {
    Options options;
    options.read_only = true;
    options.verifier = std::make_shared<note::Verifier>(key->verifier());
    options.verify_all_signatures = all_signatures;
    return testing::open_ledger(path, options)->verify();
  };
  const VerifyReport sampled = verify_with(false);
  ASSERT_LEDGER_OK(sampled.status);
  EXPECT_EQ(sampled.checkpoints_checked, static_cast<std::uint64_t>(kAppends));
  EXPECT_LT(sampled.signatures_verified, static_cast<std::uint64_t>(kAppends));
  EXPECT_GE(sampled.signatures_verified, 2u);
  EXPECT_EQ(verify_with(true).signatures_verified, static_cast<std::uint64_t>(kAppends));

  const std::string pristine = dir.file("pristine.db");
  ASSERT_EQ(testing::raw_sql(path, "VACUUM INTO '" + pristine + "'"), "");
  // Signed by the log key, but over leaves 0..9 with leaf 3 replaced.
  std::vector<Hash> other(leaves.begin(), leaves.begin() + 10);
  other[3] = merkle::leaf_hash("not the entry");
  const Hash wrong = merkle::root(other);
  const std::string equivocation = sign_checkpoint(*key, 10, wrong);
  ASSERT_EQ(
      testing::raw_sql(path, "INSERT INTO checkpoints (size, root, note, time) VALUES (10, X'" +
                                 to_hex(wrong) + "', '" + equivocation + "', 'now')"),
      "");
  for (bool all : {false, true}) {
    const VerifyReport report = verify_with(all);
    EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
    EXPECT_NE(report.status.message().find("does not match entries 0..10"), std::string::npos)
        << report.status.message();
  }
  // The entries' own root at size 20, signed by a key of the same name.
  const Hash right = merkle::root(std::vector<Hash>(leaves.begin(), leaves.begin() + 20));
  const std::string forged = sign_checkpoint(*new_key(key->name), 20, right);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
  std::filesystem::copy_file(pristine, path);
  ASSERT_LEDGER_OK(verify_with(false).status);
  ASSERT_EQ(
      testing::raw_sql(path, "INSERT INTO checkpoints (size, root, note, time) VALUES (20, X'" +
                                 to_hex(right) + "', '" + forged + "', 'now')"),
      "");
  const VerifyReport every = verify_with(true);
  EXPECT_TRUE(every.status.is_corruption());
  EXPECT_NE(every.status.message().find("not signed by the log key"), std::string::npos)
      << every.status.message();
}

// verify reads the checkpoints in id order when their sizes never decrease and
// otherwise in size order; the roots are compared with merkle::root of the leaves.
TEST(SignedLedgerTest, CheckpointsOutOfIdOrderAreCheckedInSizeOrder) {
  TempDir dir(/*prefer_memory=*/true);
  auto key = new_key();
  constexpr int kAppends = 30;
  std::vector<Hash> leaves;
  auto verify = [&](const std::string& path) {
    Options options;
    options.read_only = true;
    options.verifier = std::make_shared<note::Verifier>(key->verifier());
    return testing::open_ledger(path, options)->verify();
  };
  auto insert = [&](const std::string& path, std::uint64_t size, const Hash& root) {
    ASSERT_EQ(testing::raw_sql(path, "INSERT INTO checkpoints (size, root, note, time) VALUES (" +
                                         std::to_string(size) + ", X'" + to_hex(root) + "', '" +
                                         sign_checkpoint(*key, size, root) + "', 'now')"),
              "");
  };

  // A true checkpoint of size 10 stored after the one of size 30.
  const std::string late = dir.file("late.db");
  append_signed(late, key, kAppends, &leaves);
  insert(late, 10, merkle::root(std::vector<Hash>(leaves.begin(), leaves.begin() + 10)));
  const VerifyReport accepted = verify(late);
  ASSERT_LEDGER_OK(accepted.status);
  EXPECT_EQ(accepted.checkpoints_checked, static_cast<std::uint64_t>(kAppends + 1));
  EXPECT_EQ(accepted.head.size, static_cast<std::uint64_t>(kAppends));
  EXPECT_EQ(accepted.head.root, merkle::root(leaves));
  // A false one of size 20 stored after it: still named by its size.
  std::vector<Hash> other(leaves.begin(), leaves.begin() + 20);
  other[7] = merkle::leaf_hash("not the entry");
  insert(late, 20, merkle::root(other));
  const VerifyReport refused = verify(late);
  EXPECT_TRUE(refused.status.is_corruption()) << refused.status.to_string();
  EXPECT_NE(refused.status.message().find("does not match entries 0..20"), std::string::npos)
      << refused.status.message();
  EXPECT_EQ(refused.entries_checked, 20u);

  // In id order, a false root at the last size: found by the tree's own check.
  const std::string last = dir.file("last.db");
  append_signed(last, key, kAppends, &leaves);
  other.assign(leaves.begin(), leaves.end());
  other[kAppends - 1] = merkle::leaf_hash("not the entry");
  insert(last, kAppends, merkle::root(other));
  const VerifyReport wrong_last = verify(last);
  EXPECT_TRUE(wrong_last.status.is_corruption()) << wrong_last.status.to_string();
  EXPECT_NE(wrong_last.status.message().find("does not match entries 0..30"), std::string::npos)
      << wrong_last.status.message();
}

TEST(SignedLedgerTest, SignCheckpointTwiceStoresOne) {
  TempDir dir(/*prefer_memory=*/true);
  auto key = new_key();
  auto ledger = testing::open_ledger(dir.file("l.db"), signed_by(key));
  ASSERT_LEDGER_OK(ledger->append(testing::verdict("c", 0), nullptr));
  StoredCheckpoint first, second;
  ASSERT_LEDGER_OK(ledger->sign_checkpoint(&first));
  ASSERT_LEDGER_OK(ledger->sign_checkpoint(&second));
  EXPECT_EQ(first.id, second.id);
  std::vector<StoredCheckpoint> all;
  ASSERT_LEDGER_OK(ledger->stored_checkpoints(&all));
  EXPECT_EQ(all.size(), 1u);
}

TEST(SignedLedgerTest, AnotherKeyCannotContinueASignedLedger) {
  TempDir dir(/*prefer_memory=*/true);
  {
    auto ledger = testing::open_ledger(dir.file("l.db"), signed_by(new_key()));
    ASSERT_LEDGER_OK(ledger->append(testing::verdict("c", 0), nullptr));
  }
  auto ledger = testing::open_ledger(dir.file("l.db"), signed_by(new_key("example.org/other")));
  const Status status = ledger->append(testing::verdict("c", 1), nullptr);
  EXPECT_TRUE(status.is_corruption()) << status.to_string();
  std::uint64_t size = 0;
  ASSERT_LEDGER_OK(ledger->size(&size));
  EXPECT_EQ(size, 1u);
}

}  // namespace
}  // namespace proofline::ledger
