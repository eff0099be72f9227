// Schema 2 -> 4 (src/ledger/schema.sql, "Migration"). The version-2 files here are
// built by plain SQLite from the shipped src/ledger/schema_v2.sql, their leaf hashes
// computed without entry_bytes() and their checkpoint signed over a root of those
// leaves: the code under test only ever opens them.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "src/ledger/checkpoint.h"
#include "src/ledger/ledger.h"
#include "src/ledger/merkle.h"
#include "tests/ledger/ledger_test_util.h"
#include "tests/support/build_paths.h"

namespace proofline::ledger {
namespace {

using nlohmann::json;
using testing::open_ledger;
using testing::raw_query;
using testing::raw_sql;
using testing::TempDir;

constexpr char kTime[] = "2026-12-16T08:00:00.000000Z";

struct Row {
  const char* kind;
  const char* claim_id;
  json payload;
};

std::vector<Row> version_2_rows() {
  return {
      {"claim_registered", "c", {{"id", "c"}, {"version", 1}, {"document", "rule one"}}},
      {"verdict",
       "c",
       {{"claim_version", 1},
        {"inputs_key", "k1"},
        {"verdict", "CONFIRMED"},
        {"rerun_of", nullptr}}},
      {"verdict",
       "c",
       {{"claim_version", 1}, {"inputs_key", "k2"}, {"verdict", "ERROR"}, {"rerun_of", nullptr}}},
      {"verdict", "c", {{"verdict", "BROKEN"}, {"note", "no job"}}},
      {"claim_amended", "c", {{"id", "c"}, {"version", 2}, {"document", "rule two"}}},
  };
}

// A version-2 ledger of `rows`, with one checkpoint over all of them signed by
// `signer`: what a schema-2 writer left behind. `before_rows` runs on the file
// before the rows go in (to build a damaged one).
void write_version_2_ledger(const std::string& path, const std::vector<Row>& rows,
                            const note::Signer& signer, const std::string& before_rows = "") {
  const std::string schema =
      testing::slurp((proofline::test_paths::source_dir() + "/src/ledger/schema_v2.sql"));
  ASSERT_NE(schema.find("schema_version', '2'"), std::string::npos);
  ASSERT_EQ(raw_sql(path, "PRAGMA journal_mode=WAL; BEGIN;" + schema + ";COMMIT;" + before_rows),
            "");
  std::vector<Hash> leaves;
  std::string insert = "BEGIN;";
  for (std::size_t seq = 0; seq < rows.size(); ++seq) {
    const std::string payload = canonical_json(rows[seq].payload);
    const Hash leaf =
        testing::independent_leaf_hash(seq, rows[seq].kind, rows[seq].claim_id, kTime, payload);
    leaves.push_back(leaf);
    insert += "INSERT INTO entries VALUES (" + std::to_string(seq) + ", '" + rows[seq].kind +
              "', '" + rows[seq].claim_id + "', '" + kTime + "', '" + payload + "', x'" +
              to_hex(leaf) + "');";
  }
  const Hash root = merkle::root(leaves);
  std::string note = sign_checkpoint(signer, leaves.size(), root);
  insert += "INSERT INTO checkpoints (size, root, note, time) VALUES (" +
            std::to_string(leaves.size()) + ", x'" + to_hex(root) + "', '" + note + "', '" + kTime +
            "'); COMMIT;";
  ASSERT_EQ(raw_sql(path, insert), "");
}

Options verifying(const std::shared_ptr<note::Signer>& key) {
  Options options;
  options.read_only = true;
  options.create_if_missing = false;
  options.verifier = std::make_shared<note::Verifier>(key->verifier());
  return options;
}

std::string leaf_hashes(const std::string& path) {
  return raw_query(path,
                   "SELECT group_concat(hex(leaf_hash), ',') FROM (SELECT leaf_hash FROM "
                   "entries ORDER BY seq)");
}

TEST(MigrationTest, AReaderLeavesAVersion2FileAsItIsAndVerifiesIt) {
  TempDir dir;
  const std::string path = dir.file("v2.db");
  const auto key = testing::new_key();
  write_version_2_ledger(path, version_2_rows(), *key);
  auto reader = open_ledger(path, verifying(key));
  ASSERT_NE(reader, nullptr);
  const VerifyReport report = reader->verify();
  ASSERT_LEDGER_OK(report.status);
  EXPECT_EQ(report.entries_checked, 5u);
  EXPECT_EQ(report.checkpoints_checked, 1u);
  EXPECT_TRUE(report.signatures_checked);
  for (const auto& [which, expected] :
       {std::pair{ClaimEntries::kClaimAndJobs, std::vector<std::uint64_t>{0, 1, 2, 4}},
        std::pair{ClaimEntries::kAll, std::vector<std::uint64_t>{0, 1, 2, 3, 4}}}) {
    std::vector<std::uint64_t> seen;
    ASSERT_LEDGER_OK(reader->for_each(
        [&](const Entry& entry) {
          seen.push_back(entry.seq);
          return true;
        },
        std::string("c"), which));
    EXPECT_EQ(seen, expected);
  }
  EXPECT_EQ(raw_query(path, "SELECT value FROM meta WHERE key = 'schema_version'"), "2");
  EXPECT_EQ(raw_query(path,
                      "SELECT count(*) FROM pragma_table_info('entries') WHERE name = "
                      "'slot'"),
            "0");
}

TEST(MigrationTest, AWriterMigratesInPlaceKeepingLeavesAndSignedCheckpoints) {
  TempDir dir;
  const std::string path = dir.file("v2.db");
  const auto key = testing::new_key();
  write_version_2_ledger(path, version_2_rows(), *key);
  const std::string leaves_before = leaf_hashes(path);
  {
    auto writer = open_ledger(path, testing::signed_by(key));
    ASSERT_NE(writer, nullptr);
  }
  EXPECT_EQ(raw_query(path, "SELECT value FROM meta WHERE key = 'schema_version'"), "5");
  EXPECT_EQ(leaf_hashes(path), leaves_before);
  // Schema 3's key of the decisive verdict, no key for the ERROR and the verdict of no job.
  EXPECT_EQ(raw_query(path,
                      "SELECT group_concat(quote(slot), ' ') FROM (SELECT slot FROM entries "
                      "ORDER BY seq)"),
            "1 '[1,\"k1\",null]' NULL NULL 2");
  EXPECT_EQ(raw_query(path,
                      "SELECT count(*) FROM sqlite_master WHERE name IN ('entries_v2', "
                      "'entries_by_claim', 'claims_registered_once', 'claims_version_once', "
                      "'verdicts_decisive_once')"),
            "0");
  // The checkpoint signed by the schema-2 writer still verifies, and with it the
  // file is schema.sql's to the text of every object.
  {
    auto reader = open_ledger(path, verifying(key));
    const VerifyReport report = reader->verify();
    ASSERT_LEDGER_OK(report.status);
    EXPECT_EQ(report.checkpoints_checked, 1u);
    EXPECT_EQ(report.covered, 5u);
  }
  // The migrated slots constrain the appends that follow.
  auto writer = open_ledger(path, testing::signed_by(key));
  EXPECT_TRUE(writer->append(testing::job_verdict("c", 1, "k1", "REFUTED"), nullptr).is_conflict());
  ASSERT_LEDGER_OK(writer->append(testing::job_verdict("c", 1, "k2", "REFUTED"), nullptr));
  EXPECT_TRUE(
      writer->append({EntryKind::kClaimAmended, "c", {{"id", "c"}, {"version", 4}}}, nullptr)
          .is_conflict());
  EXPECT_TRUE(
      writer->append({EntryKind::kClaimRegistered, "c", {{"id", "c"}, {"version", 1}}}, nullptr)
          .is_conflict());
  ASSERT_LEDGER_OK(
      writer->append({EntryKind::kClaimAmended, "c", {{"id", "c"}, {"version", 3}}}, nullptr));
  auto reader = open_ledger(path, verifying(key));
  const VerifyReport report = reader->verify();
  ASSERT_LEDGER_OK(report.status);
  EXPECT_EQ(report.entries_checked, 7u);
  EXPECT_EQ(report.checkpoints_checked, 3u);
}

TEST(MigrationTest, VerifyStillFindsARowForgedAfterTheMigration) {
  TempDir dir;
  const std::string path = dir.file("v2.db");
  const auto key = testing::new_key();
  write_version_2_ledger(path, version_2_rows(), *key);
  { auto writer = open_ledger(path, testing::signed_by(key)); }
  ASSERT_EQ(raw_sql(path, std::string(testing::kDropTriggers) +
                              "UPDATE entries SET payload = replace(payload, 'CONFIRMED', "
                              "'REFUTED') WHERE seq = 1"),
            "");
  auto reader = open_ledger(path, verifying(key));
  const VerifyReport report = reader->verify();
  EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
  EXPECT_EQ(report.status.bad_seq(), std::optional<std::uint64_t>(1)) << report.status.to_string();
}

TEST(MigrationTest, AVersion2FileWithAlteredConstraintsIsNotMigrated) {
  TempDir dir;
  const std::string path = dir.file("v2.db");
  const auto key = testing::new_key();
  std::vector<Row> rows = version_2_rows();
  rows.push_back({"claim_registered", "c", {{"id", "c"}, {"version", 1}, {"document", "again"}}});
  // Someone dropped schema 2's constraints and registered c twice.
  write_version_2_ledger(path, rows, *key,
                         "DROP INDEX claims_registered_once; DROP INDEX claims_version_once; "
                         "DROP TRIGGER claims_version_next;");
  std::unique_ptr<Ledger> writer;
  const Status status = Ledger::open(path, testing::signed_by(key), &writer);
  EXPECT_TRUE(status.is_corruption()) << status.to_string();
  EXPECT_EQ(status.message().rfind(path + ": cannot migrate", 0), 0u) << status.message();
  EXPECT_NE(status.message().find("claims_registered_once"), std::string::npos) << status.message();
  EXPECT_EQ(status.message().find('\n'), std::string::npos);
  EXPECT_EQ(raw_query(path, "SELECT value FROM meta WHERE key = 'schema_version'"), "2");
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM entries"), "6");
}

TEST(MigrationTest, AVersion2EntrySchema3RefusesStopsTheMigrationAndChangesNothing) {
  TempDir dir;
  const std::string path = dir.file("v2.db");
  const auto key = testing::new_key();
  std::vector<Row> rows = version_2_rows();
  // Schema 2's trigger took version 1.0 for 1 (json_extract gives a number);
  // schema 3 holds the version to the integer the writer gives.
  rows.push_back({"claim_registered", "d", {{"id", "d"}, {"version", 1.0}}});
  write_version_2_ledger(path, rows, *key);
  const std::string schema_before =
      raw_query(path, "SELECT group_concat(sql, ';') FROM sqlite_master");
  std::unique_ptr<Ledger> writer;
  const Status status = Ledger::open(path, testing::signed_by(key), &writer);
  EXPECT_TRUE(status.is_corruption()) << status.to_string();
  EXPECT_EQ(status.message().rfind(path + ": cannot migrate", 0), 0u) << status.message();
  EXPECT_EQ(status.message().find('\n'), std::string::npos);
  EXPECT_EQ(raw_query(path, "SELECT value FROM meta WHERE key = 'schema_version'"), "2");
  EXPECT_EQ(raw_query(path, "SELECT group_concat(sql, ';') FROM sqlite_master"), schema_before);
  // Still readable, and intact.
  auto reader = open_ledger(path, verifying(key));
  ASSERT_LEDGER_OK(reader->verify().status);
}

TEST(MigrationTest, WritersOpeningAVersion2FileAtOnceMigrateItOnce) {
  TempDir dir;
  const std::string path = dir.file("v2.db");
  const auto key = testing::new_key();
  write_version_2_ledger(path, version_2_rows(), *key);
  constexpr int kWriters = 4;
  std::vector<pid_t> children;
  for (int i = 0; i < kWriters; ++i) {
    const pid_t child = ::fork();
    if (child == 0) {
      std::unique_ptr<Ledger> writer;
      Options options = testing::signed_by(key);
      bool ok = Ledger::open(path, options, &writer).ok();
      ok = ok && writer
                     ->append({EntryKind::kVerdict,
                               "c",
                               {{"claim_version", 2},
                                {"inputs_key", "w" + std::to_string(i)},
                                {"verdict", "CONFIRMED"},
                                {"rerun_of", nullptr}}},
                              nullptr)
                     .ok();
      ::_exit(ok ? 0 : 1);
    }
    children.push_back(child);
  }
  for (pid_t child : children) {
    int wait_status = 0;
    ASSERT_EQ(::waitpid(child, &wait_status, 0), child);
    EXPECT_TRUE(WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0);
  }
  auto reader = open_ledger(path, verifying(key));
  const VerifyReport report = reader->verify();
  ASSERT_LEDGER_OK(report.status);
  EXPECT_EQ(report.entries_checked, 5u + kWriters);
}

}  // namespace
}  // namespace proofline::ledger
