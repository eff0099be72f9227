// Schema 4 -> 5 on a real file: tests/ledger/data/schema4/v4.db was written by the
// proofline program of the schema-4 build (claims, verdicts, an ERROR and its
// rerun, a forced rerun, an amendment and a BROKEN verdict of it, a tree head,
// signed checkpoints; its README says how), not by the code under test. Each test
// works on a copy; the claims map the migration builds is checked against one
// recomputed with OpenSSL (tests/ledger/independent_claims_map.h).
#include <gtest/gtest.h>

#include <string>

#include "src/ledger/ledger.h"
#include "src/ledger/signing.h"
#include "tests/ledger/independent_claims_map.h"
#include "tests/ledger/ledger_test_util.h"
#include "tests/support/build_paths.h"

namespace proofline::ledger {
namespace {

using testing::raw_query;
using testing::raw_sql;
using testing::run_proofline;
using testing::TempDir;

// The fixture copied into `dir` as ledger.db with its key files; returns its path.
std::string copy_fixture(const TempDir& dir) {
  return testing::copy_ledger_fixture(
      dir, test_paths::source_dir() + "/tests/ledger/data/schema4/v4.db");
}

using testing::leaf_hashes;
using testing::schema_version;

void migrate(const std::string& path) {
  std::unique_ptr<Ledger> writer;
  std::string generated;
  Options options;
  options.signer_state = path + ".key.state";
  const Status status = open_signed(path, path + ".key", options, &writer, &generated);
  ASSERT_TRUE(status.ok()) << status.to_string();
}

// The stored map tables hold exactly `map`.
void expect_tables_hold(const std::string& path, const testing::IndependentMap& map) {
  ASSERT_FALSE(map.records.empty());  // the fixture's claims: the loop below checks each
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM claims_map_records"),
            std::to_string(map.records.size()));
  for (const auto& [id, record] : map.records) {
    const auto row = testing::rows_of(path,
                                      "SELECT entries, claim_entries, hex(chain) FROM "
                                      "claims_map_records WHERE claim_id = '" +
                                          id + "'");
    ASSERT_EQ(row.size(), 1u) << id;
    EXPECT_EQ(row[0][0], std::to_string(record.entries)) << id;
    EXPECT_EQ(row[0][1], std::to_string(record.claim_entries)) << id;
    EXPECT_EQ(row[0][2], testing::hex_upper(record.chain)) << id;
  }
  EXPECT_EQ(raw_query(path, "SELECT hex(hash) FROM claims_map_nodes WHERE depth = 0"),
            testing::hex_upper(map.root));
}

TEST(Schema4FixtureTest, AReaderLeavesItAsItIsAndAWriterMigratesItBuildingTheClaimsMap) {
  TempDir dir;
  const std::string path = copy_fixture(dir);
  ASSERT_EQ(schema_version(path), "4");
  const std::string leaves = leaf_hashes(path);
  testing::CommandResult result = run_proofline(dir, "--ledger ledger.db verify");
  EXPECT_EQ(result.status, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("intact: 9 entries"), std::string::npos) << result.out;
  result = run_proofline(dir, "--ledger ledger.db show flaky");
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("BROKEN"), std::string::npos) << result.out;
  EXPECT_EQ(schema_version(path), "4");

  migrate(path);
  EXPECT_EQ(schema_version(path), "5");
  EXPECT_EQ(leaf_hashes(path), leaves) << "the migration changed no leaf";
  const testing::IndependentMap map = testing::independent_map(path);
  ASSERT_EQ(map.records.size(), 2u);
  EXPECT_EQ(map.records.at("flaky").entries, 5u);
  EXPECT_EQ(map.records.at("flaky").claim_entries, 2u);
  expect_tables_hold(path, map);
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM entries WHERE claims_map IS NOT NULL"), "0");
  result = run_proofline(dir, "--ledger ledger.db verify");
  EXPECT_EQ(result.status, 0) << result.out << result.err;

  // The first signed append writes the first root: the map rebuilt and compared.
  result = run_proofline(dir, "--ledger ledger.db head --publish");
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(raw_query(path, "SELECT hex(claims_map) FROM entries WHERE seq = 9"),
            testing::hex_upper(map.root));
  result = run_proofline(dir, "--ledger ledger.db verify");
  EXPECT_EQ(result.status, 0) << result.out << result.err;

  // From then on a verdict taken out of its claim is refused.
  ASSERT_EQ(raw_sql(path,
                    "DROP TRIGGER entries_no_update; UPDATE entries SET claim_id = 'zzz', "
                    "slot = NULL WHERE seq = 7"),
            "");
  result = run_proofline(dir, "--ledger ledger.db show flaky");
  EXPECT_EQ(result.status, 1) << result.out << result.err;
  EXPECT_NE(result.err.find("claim 'flaky'"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("removed or relabelled"), std::string::npos) << result.err;
}

TEST(Schema4FixtureTest, MapTablesEditedBeforeTheFirstRootAreNotSigned) {
  TempDir dir;
  const std::string path = copy_fixture(dir);
  migrate(path);
  // Claim flaky's BROKEN verdict (entry 7) taken out and the map made to agree.
  const std::string checkpoints = raw_query(path, "SELECT count(*) FROM checkpoints");
  ASSERT_EQ(raw_sql(path, "UPDATE claims_map_records SET entries = 4 WHERE claim_id = 'flaky'"),
            "");
  const testing::CommandResult result = run_proofline(dir, "--ledger ledger.db head --publish");
  EXPECT_EQ(result.status, 1) << result.out << result.err;
  EXPECT_NE(result.err.find("record of claim 'flaky'"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("refusing to sign"), std::string::npos) << result.err;
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM entries"), "9");
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM checkpoints"), checkpoints);
}

TEST(Schema4FixtureTest, TheSchema3FixtureMigratesToTheSameMap) {
  TempDir dir;
  const std::string path = testing::copy_ledger_fixture(
      dir, test_paths::source_dir() + "/tests/ledger/data/schema3/v3.db");
  migrate(path);
  EXPECT_EQ(schema_version(path), "5");
  expect_tables_hold(path, testing::independent_map(path));
}

}  // namespace
}  // namespace proofline::ledger
