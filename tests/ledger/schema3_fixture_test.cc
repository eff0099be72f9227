// Schema 3 -> 4 on a real file: tests/ledger/data/schema3/v3.db was written by the
// proofline program of the schema-3 build (claims, verdicts, an ERROR and its rerun,
// a forced rerun, an amendment, a tree head, signed checkpoints; its README says
// how), not by the code under test. Each test works on a copy, migrated by the
// proofline program or by the library, and checks the keys the migration stores
// against the ones src/claims/verdict_key.h computes from the payloads.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "src/claims/verdict_key.h"
#include "src/ledger/job_leases.h"
#include "src/ledger/ledger.h"
#include "src/ledger/signing.h"
#include "tests/ledger/ledger_test_util.h"
#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"

namespace proofline::ledger {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::raw_query;
using testing::raw_sql;
using testing::run_proofline;
using testing::TempDir;

// grow's job (claim version 1): decided by entry 2, rerun (rerun_of 2) by entry 5.
constexpr char kGrowInputs[] = "a72dc818bcd164b552acbbf2883e66c4fe5c9481d16b7b91b0cfe7f9762c8db8";
// flaky's job of version 1: an ERROR (entry 3), then its rerun BROKEN (entry 4).
constexpr char kFlakyInputs[] = "5a5a7a68d753ef5af704fdf0de834b69828a2ba2c422b8b70ab888af97338178";

// The fixture copied into `dir` as ledger.db with its key files; returns its path.
std::string copy_fixture(const TempDir& dir) {
  return testing::copy_ledger_fixture(
      dir, test_paths::source_dir() + "/tests/ledger/data/schema3/v3.db");
}

using testing::leaf_hashes;
using testing::schema_version;

std::string slots(const std::string& path) {
  return raw_query(path,
                   "SELECT group_concat(quote(slot), ' ') FROM (SELECT slot FROM entries "
                   "ORDER BY seq)");
}

// Every verdict entry of `ledger`, read back, with the key its payload gives.
struct ReadVerdict {
  Entry entry;
  std::optional<UniqueKey> computed;
};
std::vector<ReadVerdict> verdicts_of(Ledger& ledger) {
  std::vector<ReadVerdict> verdicts;
  EXPECT_TRUE(ledger
                  .for_each([&](const Entry& entry) {
                    if (entry.kind == EntryKind::kVerdict) {
                      verdicts.push_back({entry, claims::verdict_unique_key(entry.payload_json())});
                    }
                    return true;
                  })
                  .ok());
  return verdicts;
}

Options writer_options(const std::string& path) {
  Options options;
  options.signer_state = path + ".key.state";  // as the proofline program keeps it
  return options;
}

std::unique_ptr<Ledger> open_writer(const std::string& path) {
  std::unique_ptr<Ledger> ledger;
  std::string generated;
  const Status status = open_signed(path, path + ".key", writer_options(path), &ledger, &generated);
  EXPECT_TRUE(status.ok()) << status.to_string();
  EXPECT_EQ(generated, "");
  return ledger;
}

// A verdict of the job (claim_version, inputs_key) of claim `claim_id`, keyed as the
// orchestrator keys it.
NewEntry verdict_of_job(const std::string& claim_id, int claim_version, const std::string& inputs,
                        const char* verdict, json rerun_of) {
  NewEntry entry{EntryKind::kVerdict,
                 claim_id,
                 {{"claim_version", claim_version},
                  {"inputs_key", inputs},
                  {"verdict", verdict},
                  {"rerun_of", rerun_of},
                  {"reason", "appended by schema3_fixture_test"}}};
  entry.unique_key = claims::verdict_unique_key(entry.payload);
  return entry;
}

TEST(Schema3FixtureTest, AReaderLeavesItAsItIsAndAWriterMigratesItToTheWritersKeys) {
  TempDir dir;
  const std::string path = copy_fixture(dir);
  ASSERT_EQ(schema_version(path), "3");
  const std::string leaves = leaf_hashes(path);
  const std::string v3_slots = slots(path);
  ASSERT_EQ(v3_slots.substr(0, 4), "1 1 ") << v3_slots;

  // Read-only: verified as the schema-3 file it is, and not migrated.
  testing::CommandResult verify = run_proofline(dir, "--ledger ledger.db verify");
  EXPECT_EQ(verify.status, 0) << verify.out << verify.err;
  EXPECT_NE(verify.out.find("intact: 9 entries"), std::string::npos) << verify.out;
  EXPECT_EQ(schema_version(path), "3");
  {
    // Its text slots read back as the keys the writer computes now, the ERROR's -4 as none.
    auto reader = testing::open_reader(path);
    const std::vector<ReadVerdict> verdicts = verdicts_of(*reader);
    ASSERT_EQ(verdicts.size(), 5u);
    for (const ReadVerdict& verdict : verdicts) {
      EXPECT_EQ(verdict.entry.unique_key, verdict.computed) << "entry " << verdict.entry.seq;
      const Status key =
          claims::check_verdict_key(verdict.entry, verdict.entry.payload_json(), path);
      EXPECT_TRUE(key.ok()) << key.to_string();
    }
    EXPECT_EQ(verdicts[1].entry.seq, 3u);
    EXPECT_EQ(verdicts[1].computed, std::nullopt) << "the ERROR decides nothing";
  }

  // The first writer (the proofline program, signing a checkpoint) migrates it.
  testing::CommandResult checkpoint = run_proofline(dir, "--ledger ledger.db checkpoint");
  EXPECT_EQ(checkpoint.status, 0) << checkpoint.out << checkpoint.err;
  EXPECT_EQ(schema_version(path), "5");
  EXPECT_EQ(leaf_hashes(path), leaves) << "the migration changed a leaf";
  // Schema 3's slots, but its -1 - seq (the ERROR, entry 3) as NULL.
  std::string expected_slots = v3_slots;
  const std::size_t minus = expected_slots.find(" -4 ");
  ASSERT_NE(minus, std::string::npos) << v3_slots;
  EXPECT_EQ(slots(path), expected_slots.replace(minus, 4, " NULL "));
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM sqlite_master WHERE name = 'entries_old'"), "0");
  {
    auto reader = testing::open_reader(path);
    const std::vector<ReadVerdict> verdicts = verdicts_of(*reader);
    ASSERT_EQ(verdicts.size(), 5u);
    for (const ReadVerdict& verdict : verdicts) {
      EXPECT_EQ(verdict.entry.unique_key, verdict.computed) << "entry " << verdict.entry.seq;
    }
    const std::string grow_key = std::string("[1,\"") + kGrowInputs + "\",null]";
    EXPECT_EQ(verdicts[0].entry.unique_key, std::optional<UniqueKey>(UniqueKey{grow_key}));
  }
  verify = run_proofline(dir, "--ledger ledger.db verify");
  EXPECT_EQ(verify.status, 0) << verify.out << verify.err;
  EXPECT_NE(verify.out.find("intact: 9 entries"), std::string::npos) << verify.out;
  EXPECT_NE(verify.out.find("every entry covered"), std::string::npos) << verify.out;
  const testing::CommandResult status = run_proofline(dir, "--ledger ledger.db status");
  EXPECT_EQ(status.status, 0) << status.out << status.err;
  EXPECT_NE(status.out.find("grow: CONFIRMED (version 1)"), std::string::npos) << status.out;

  // A second writer finds it migrated and changes nothing.
  const std::string migrated = slots(path);
  { auto writer = open_writer(path); }
  EXPECT_EQ(slots(path), migrated);
  EXPECT_EQ(schema_version(path), "5");
}

TEST(Schema3FixtureTest, AfterTheMigrationASecondDecisiveVerdictIsRefusedAndAnErrorAccepted) {
  TempDir dir;
  const std::string path = copy_fixture(dir);
  auto writer = open_writer(path);  // migrates
  ASSERT_NE(writer, nullptr);
  ASSERT_EQ(schema_version(path), "5");

  // grow's job is decided (entry 2) and its first rerun recorded (entry 5).
  for (const json& rerun_of : {json(nullptr), json(2)}) {
    const Status status =
        writer->append(verdict_of_job("grow", 1, kGrowInputs, "BROKEN", rerun_of), nullptr);
    EXPECT_TRUE(status.is_conflict()) << rerun_of << ": " << status.to_string();
  }
  // flaky's version-1 job was decided by the ERROR's rerun (entry 4).
  EXPECT_TRUE(
      writer->append(verdict_of_job("flaky", 1, kFlakyInputs, "CONFIRMED", nullptr), nullptr)
          .is_conflict());
  // An ERROR (a rerun that failed) decides nothing and is accepted, again and again.
  std::uint64_t error = 0;
  ASSERT_LEDGER_OK(
      writer->append(verdict_of_job("grow", 1, kGrowInputs, "ERROR", nullptr), &error));
  ASSERT_LEDGER_OK(writer->append(verdict_of_job("grow", 1, kGrowInputs, "ERROR", 5), nullptr));
  EXPECT_EQ(error, 9u);
  // A forced rerun of the rerun is a new measurement.
  std::uint64_t rerun = 0;
  ASSERT_LEDGER_OK(writer->append(verdict_of_job("grow", 1, kGrowInputs, "CONFIRMED", 5), &rerun));
  EXPECT_TRUE(
      writer->append(verdict_of_job("grow", 1, kGrowInputs, "BROKEN", 5), nullptr).is_conflict());

  // The lease finds the job's latest decisive verdict, through the migrated keys too.
  std::unique_ptr<JobLeases> leases;
  ASSERT_LEDGER_OK(JobLeases::open(*writer, &leases));
  LeaseRequest request;
  request.decided_key_prefix = claims::decisive_key_prefix(1, kGrowInputs);
  LeaseGrant grant;
  ASSERT_LEDGER_OK(leases->take({"grow", 1, kGrowInputs}, request, &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kDecided);
  EXPECT_EQ(grant.decided_seq, rerun);
  request.decided_key_prefix = claims::decisive_key_prefix(1, kFlakyInputs);
  ASSERT_LEDGER_OK(leases->take({"flaky", 1, kFlakyInputs}, request, &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kDecided);
  EXPECT_EQ(grant.decided_seq, 4u) << "the ERROR of entry 3 decided nothing";
  leases.reset();
  writer.reset();

  const testing::CommandResult verify = run_proofline(dir, "--ledger ledger.db verify");
  EXPECT_EQ(verify.status, 0) << verify.out << verify.err;
  EXPECT_NE(verify.out.find("intact: 12 entries"), std::string::npos) << verify.out;
  const testing::CommandResult status = run_proofline(dir, "--ledger ledger.db status");
  EXPECT_EQ(status.status, 0) << status.out << status.err;
}

// The orchestrator's own writes into the migrated file, as real proofline runs: a
// new claim whose agent fails once (an ERROR, no key), is rerun (decisive, keyed),
// skipped when decided, and forced (a rerun, keyed apart); the old jobs stay decided.
TEST(Schema3FixtureTest, RunsOnTheMigratedFileKeyTheirVerdictsAsTheClaimsLibrarySays) {
  TempDir dir;
  const std::string path = copy_fixture(dir);
  const std::string marker = dir.file("failed-once");
  test_support::write_file(
      dir.file("agent.sh"),
      "#!/bin/sh\nif [ ! -e '" + marker + "' ]; then : > '" + marker +
          "'; echo 'fails once' >&2; exit 3; fi\n"
          R"(echo '{"protocol": 1, "agent": {"name": "a", "version": "1"}, )"
          R"("metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 3.0]}}, "checks": []}')"
          "\n");
  fs::permissions(dir.file("agent.sh"), fs::perms::owner_all);
  const json claim = {
      {"id", "third"},
      {"title", "Third"},
      {"statement", "y doubles"},
      {"metrics", {{"y", "series"}}},
      {"rule",
       {{"let", {{"gain", "last(y) / first(y)"}}},
        {"confirmed", "gain >= 2"},
        {"broken", "gain < 2"}}},
      {"rebuilds", json::array({{{"agent", "./agent.sh"}, {"params", json::object()}}})},
      {"skeptics", json::array()},
      {"quorum", 1}};
  test_support::write_file(dir.file("third.json"), claim.dump());
  const std::string run = "--ledger ledger.db run --unconfined -j1 third";
  testing::CommandResult result = run_proofline(dir, "--ledger ledger.db register third.json");
  ASSERT_EQ(result.status, 0) << result.out << result.err;
  EXPECT_EQ(schema_version(path), "5");
  result = run_proofline(dir, run);
  EXPECT_EQ(result.status, 1) << result.out << result.err;  // the ERROR
  result = run_proofline(dir, run);
  EXPECT_EQ(result.status, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("CONFIRMED"), std::string::npos) << result.out;
  result = run_proofline(dir, run);
  EXPECT_EQ(result.status, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("skipped, CONFIRMED already recorded in ledger entry 11"),
            std::string::npos)
      << result.out;
  result = run_proofline(dir, run + " --force");
  EXPECT_EQ(result.status, 0) << result.out << result.err;

  auto reader = testing::open_reader(path);
  const std::vector<ReadVerdict> verdicts = verdicts_of(*reader);
  ASSERT_EQ(verdicts.size(), 8u);
  for (const ReadVerdict& verdict : verdicts) {
    EXPECT_EQ(verdict.entry.unique_key, verdict.computed) << "entry " << verdict.entry.seq;
  }
  // Entries 10 (ERROR), 11 (decisive) and 12 (its forced rerun) of the new claim.
  EXPECT_EQ(verdicts[5].entry.seq, 10u);
  const std::string inputs = verdicts[5].entry.payload_json().at("inputs_key");
  EXPECT_EQ(verdicts[5].entry.unique_key, std::nullopt);
  EXPECT_EQ(verdicts[6].entry.unique_key,
            std::optional<UniqueKey>(UniqueKey{"[1,\"" + inputs + "\",null]"}));
  EXPECT_EQ(verdicts[7].entry.unique_key,
            std::optional<UniqueKey>(UniqueKey{"[1,\"" + inputs + "\",11]"}));
  reader.reset();
  result = run_proofline(dir, "--ledger ledger.db verify");
  EXPECT_EQ(result.status, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("intact: 13 entries"), std::string::npos) << result.out;

  // A writer with a modified binary stores a second decisive verdict of the job under
  // a key of its own: the run's reading of what is recorded (every verdict of the
  // ledger in one read, by the fast field reader) refuses it before running anything.
  {
    auto writer = open_writer(path);
    ASSERT_NE(writer, nullptr);
    NewEntry forged{EntryKind::kVerdict, "third", verdicts[6].entry.payload_json()};
    forged.unique_key = UniqueKey{verdicts[6].entry.unique_key->text + " "};
    ASSERT_LEDGER_OK(writer->append(forged, nullptr));
  }
  result = run_proofline(dir, run);
  EXPECT_EQ(result.status, 1) << result.out << result.err;
  EXPECT_NE(result.err.find("ledger entry 13 (verdict of claim \"third\"): stored unique key"),
            std::string::npos)
      << result.err;
}

// A writer with the key and a modified binary stores a second decisive verdict of
// grow's job under a key of its own. The log is intact (the key is not in the leaf,
// and verify does not judge verdicts); every reader that judges from verdicts
// recomputes the key from the payload and refuses the entry.
TEST(Schema3FixtureTest, AKeyThatDisagreesWithItsPayloadIsRefusedByTheReaders) {
  TempDir dir;
  const std::string path = copy_fixture(dir);
  {
    auto writer = open_writer(path);
    ASSERT_NE(writer, nullptr);
    NewEntry forged = verdict_of_job("grow", 1, kGrowInputs, "BROKEN", nullptr);
    forged.unique_key = UniqueKey{forged.unique_key->text + " "};
    ASSERT_LEDGER_OK(writer->append(forged, nullptr));
  }
  const testing::CommandResult verify = run_proofline(dir, "--ledger ledger.db verify");
  EXPECT_EQ(verify.status, 0) << verify.out << verify.err;
  for (const char* command : {"status", "show grow", "report --output report.md"}) {
    const testing::CommandResult read =
        run_proofline(dir, std::string("--ledger ledger.db ") + command);
    EXPECT_EQ(read.status, 1) << command << ": " << read.out << read.err;
    EXPECT_NE(read.err.find("ledger entry 9 (verdict of claim \"grow\"): stored unique key"),
              std::string::npos)
        << command << ": " << read.err;
    EXPECT_EQ(read.err.find('\n'), read.err.size() - 1) << command << ": " << read.err;
  }
}

TEST(Schema3FixtureTest, AnAlteredSchema3FileIsNotMigrated) {
  TempDir dir;
  const std::string path = copy_fixture(dir);
  ASSERT_EQ(raw_sql(path, "DROP TRIGGER claims_version_next"), "");
  const std::string schema_before =
      raw_query(path, "SELECT group_concat(sql, ';') FROM sqlite_master");
  std::unique_ptr<Ledger> writer;
  std::string generated;
  const Status status = open_signed(path, path + ".key", writer_options(path), &writer, &generated);
  EXPECT_TRUE(status.is_corruption()) << status.to_string();
  EXPECT_EQ(
      status.message().rfind(path + ": cannot migrate the ledger from schema version 3 to 5", 0),
      0u)
      << status.message();
  EXPECT_NE(status.message().find("claims_version_next"), std::string::npos) << status.message();
  EXPECT_EQ(status.message().find('\n'), std::string::npos);
  EXPECT_EQ(schema_version(path), "3");
  EXPECT_EQ(raw_query(path, "SELECT group_concat(sql, ';') FROM sqlite_master"), schema_before);
}

}  // namespace
}  // namespace proofline::ledger
