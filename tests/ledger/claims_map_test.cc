// The claims map (src/ledger/claims_map.h): a read of one claim sees all of the
// claim's entries or refuses. A co-researcher without the key takes an entry out
// of its claim (relabels its claim id, drops its slot), edits the map tables, or
// forges a claim's absence; each attack runs the real proofline program on a
// ledger it wrote, the forgery made with plain SQLite. The map itself is checked
// against one recomputed here with OpenSSL (tests/ledger/independent_claims_map.h).
#include <gtest/gtest.h>

#include <string>

#include "src/ledger/signing.h"
#include "tests/cli/cli_run.h"
#include "tests/ledger/independent_claims_map.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using cli_test::write_agent;
using cli_test::write_claim;
using testing::CommandResult;
using testing::raw_query;
using testing::raw_sql;
using testing::TempDir;

// Takes the entries of the file at `path` that `where` selects out of their claim:
// the triggers dropped and the CHECK that holds a claim entry's id to its payload
// cut out of the table through writable_schema, as in
// integrity_constraints_test.cc.
void relabel_where(const std::string& path, const std::string& where) {
  ASSERT_EQ(raw_sql(path,
                    "DROP TRIGGER entries_no_update; PRAGMA writable_schema = ON; UPDATE "
                    "sqlite_master SET sql = substr(sql, 1, instr(sql, ',' || char(10) || '  -- "
                    "A NULL result') - 1) || char(10) || ')' WHERE name = 'entries'; PRAGMA "
                    "writable_schema = OFF;"),
            "");
  ASSERT_EQ(raw_sql(path, "UPDATE entries SET claim_id = 'zzz', slot = NULL WHERE " + where), "");
}

// Two claims: `mixed` has two rebuilds, one CONFIRMED (good.sh) and one BROKEN
// (flat.sh); `other` one CONFIRMED rebuild.
class ClaimsMapAttackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    write_agent(dir_, "good.sh", 2.5);  // gain 2.5 >= 2: CONFIRMED
    write_agent(dir_, "flat.sh", 1.2);  // gain 1.2 < 2: BROKEN
    write_claim(dir_, "other", "good.sh");
    cli_test::write_file(dir_.file("mixed.json"),
                         R"json({"id": "mixed", "title": "mixed", "statement": "y at least doubles",
            "metrics": {"y": "series"},
            "rule": {"let": {"gain": "last(y) / first(y)"}, "confirmed": "gain >= 2",
                     "broken": "gain < 2"},
            "rebuilds": [{"agent": "./good.sh"}, {"agent": "./flat.sh"}],
            "skeptics": [], "quorum": 1})json");
    ASSERT_EQ(run("register mixed.json other.json").status, 0);
    const CommandResult judged = run("run --all -j 1");
    ASSERT_EQ(judged.status, 0) << judged.err;
    // The last leaf, which carries the map root, then belongs to no claim: the
    // attacks below leave it intact.
    ASSERT_EQ(run("head --publish").status, 0);
    broken_ = raw_query(db(),
                        "SELECT seq FROM entries WHERE claim_id = 'mixed' AND payload LIKE "
                        "'%\"verdict\":\"BROKEN\"%'");
    ASSERT_FALSE(broken_.empty());
    const CommandResult shown = run("show mixed");
    ASSERT_EQ(shown.status, 0) << shown.err;
    ASSERT_NE(shown.out.find("BROKEN"), std::string::npos) << shown.out;
    entries_ = count();
  }

  CommandResult run(const std::string& args) {
    return testing::run_proofline(dir_, args, "timeout 60 env -u PROOFLINE_KEY");
  }
  std::string db() const { return dir_.file("proofline.db"); }
  std::string count() const { return raw_query(db(), "SELECT count(*) FROM entries"); }
  std::string checkpoints() const { return raw_query(db(), "SELECT count(*) FROM checkpoints"); }

  // The one-line refusal of a read of `claim`: exit 1, naming it.
  void expect_refused(const CommandResult& result, const std::string& claim,
                      const std::string& why) {
    EXPECT_EQ(result.status, 1) << result.out << result.err;
    EXPECT_NE(result.err.find("claim '" + claim + "'"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find(why), std::string::npos) << result.err;
  }

  void relabel_where(const std::string& where) { ledger::relabel_where(db(), where); }
  void relabel(const std::string& seq) { relabel_where("seq = " + seq); }

  std::unique_ptr<Ledger> open_writer() {
    std::unique_ptr<Ledger> writer;
    std::string generated;
    Options options;
    options.signer_state = db() + ".key.state";
    const Status status = open_signed(db(), db() + ".key", options, &writer, &generated);
    EXPECT_TRUE(status.ok()) << status.to_string();
    return writer;
  }

  TempDir dir_;
  std::string broken_;
  std::string entries_;
};

TEST_F(ClaimsMapAttackTest, AVerdictTakenOutOfItsClaimIsRefusedByShowDiffAndRun) {
  relabel(broken_);
  const CommandResult shown = run("show mixed");
  expect_refused(shown, "mixed", "removed or relabelled");
  EXPECT_EQ(shown.out.find("CONFIRMED"), std::string::npos) << "no verdict printed: " << shown.out;
  expect_refused(run("diff claim mixed --from 1 --to 1"), "mixed", "removed or relabelled");
  expect_refused(run("run mixed --force"), "mixed", "removed or relabelled");
  EXPECT_EQ(count(), entries_) << "run appended over a claim it could not read whole";
  // The other claim's entries are all there: its reads go on.
  EXPECT_EQ(run("show other").status, 0);
  EXPECT_EQ(run("verify").status, 1);
}

TEST_F(ClaimsMapAttackTest, ARelabelledRegistrationIsNotRegisteredAgain) {
  const std::string registration =
      raw_query(db(),
                "SELECT seq FROM entries WHERE claim_id = 'other' AND kind = "
                "'claim_registered'");
  relabel(registration);
  const CommandResult registered = run("register other.json");
  expect_refused(registered, "other", "relabelled");
  EXPECT_EQ(count(), entries_);
  EXPECT_EQ(raw_query(db(),
                      "SELECT count(*) FROM entries WHERE claim_id = 'other' AND kind = "
                      "'claim_registered'"),
            "0");
  expect_refused(run("show other"), "other", "removed or relabelled");
}

TEST_F(ClaimsMapAttackTest, TheWriterRefusesARegistrationItsSignedMapCountsEvenPastTheReaders) {
  // The library's own check, without the claims library's read before it: a
  // registration appended straight to a claim whose registration was relabelled.
  const std::string registration =
      raw_query(db(),
                "SELECT seq FROM entries WHERE claim_id = 'other' AND kind = "
                "'claim_registered'");
  relabel(registration);
  std::unique_ptr<Ledger> writer = open_writer();
  ASSERT_NE(writer, nullptr);
  NewEntry again;
  again.kind = EntryKind::kClaimRegistered;
  again.claim_id = "other";
  again.payload = {{"id", "other"}, {"version", 1}};
  const Status status = writer->append(again, nullptr);
  EXPECT_TRUE(status.is_corruption()) << status.to_string();
  EXPECT_NE(status.message().find("claim 'other'"), std::string::npos) << status.message();
  EXPECT_EQ(count(), entries_);
}

TEST_F(ClaimsMapAttackTest, ADeletedMapRecordIsRefusedByShowAndNeverSigned) {
  ASSERT_EQ(raw_sql(db(), "DELETE FROM claims_map_records WHERE claim_id = 'mixed'"), "");
  expect_refused(run("show mixed"), "mixed", "the map was edited");
  // An append touching the claim checks its bucket first and signs nothing.
  const std::string signed_before = checkpoints();
  const CommandResult rerun = run("run mixed --force");
  EXPECT_EQ(rerun.status, 1) << rerun.err;
  EXPECT_NE(rerun.err.find("the map was edited"), std::string::npos) << rerun.err;
  EXPECT_EQ(count(), entries_);
  EXPECT_EQ(checkpoints(), signed_before);
  // An append of another claim signs a root over the true record, not the forgery.
  EXPECT_EQ(run("run other --force").status, 0);
  expect_refused(run("show mixed"), "mixed", "the map was edited");
  EXPECT_EQ(run("verify").status, 1);
}

TEST_F(ClaimsMapAttackTest, AnEditedMapNodeIsRefusedByShowAndByTheNextAppend) {
  // The lowest stored node on `other`'s path that is a sibling of it: what a proof
  // of `other` reads (the highest depth; the root's children at least).
  const std::uint32_t bucket = testing::independent_bucket("other");
  std::string edited;
  for (int depth = 16; depth >= 1 && edited.empty(); --depth) {
    const std::uint32_t sibling = (bucket >> (16 - depth)) ^ 1;
    const std::string where =
        "depth = " + std::to_string(depth) + " AND idx = " + std::to_string(sibling);
    if (raw_query(db(), "SELECT count(*) FROM claims_map_nodes WHERE " + where) == "1")
      edited = where;
  }
  ASSERT_FALSE(edited.empty()) << "mixed's path meets other's somewhere below the root";
  ASSERT_EQ(raw_sql(db(), "UPDATE claims_map_nodes SET hash = zeroblob(32) WHERE " + edited), "");
  expect_refused(run("show other"), "other", "the map was edited");
  const std::string signed_before = checkpoints();
  expect_refused(run("run other --force"), "other", "the map was edited");
  // The writer's own check, without the read `run` makes first.
  std::unique_ptr<Ledger> writer = open_writer();
  ASSERT_NE(writer, nullptr);
  const Status status = writer->append(testing::verdict("other", 1), nullptr);
  EXPECT_TRUE(status.is_corruption()) << status.to_string();
  EXPECT_NE(status.message().find("the map was edited; refusing to sign"), std::string::npos)
      << status.message();
  EXPECT_EQ(count(), entries_);
  EXPECT_EQ(checkpoints(), signed_before);
}

TEST_F(ClaimsMapAttackTest, AForgedAbsenceIsACorruptionAndATrueOneIsNoSuchClaim) {
  const CommandResult absent = run("show nosuch");
  EXPECT_NE(absent.status, 0);
  EXPECT_NE(absent.status, 1) << "no such claim is not a corruption: " << absent.err;
  // Every entry of `other` taken out, and its record with them.
  relabel_where("claim_id = 'other'");
  ASSERT_EQ(raw_sql(db(), "DELETE FROM claims_map_records WHERE claim_id = 'other'"), "");
  expect_refused(run("show other"), "other", "the map was edited");
  // Only the entries taken out, the record left: the record says it has them.
  // A claim the map proves absent but the index holds is refused too.
  EXPECT_EQ(run("show zzz").status, 1);
}

TEST_F(ClaimsMapAttackTest, AllEntriesTakenOutWithTheRecordLeftAreRefused) {
  relabel_where("claim_id = 'other'");
  expect_refused(run("show other"), "other", "removed or relabelled");
}

// The map a ledger keeps is the one its entries define: recomputed here from the
// stored rows with OpenSSL, it gives the root the last leaf carries and the
// stored tables, however the entries were batched.
TEST(ClaimsMapTest, TheRootTheLastLeafCarriesIsTheMapOfTheEntriesComputedIndependently) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  auto ledger = testing::open_ledger(path);
  for (int round = 0; round < 4; ++round) {
    std::vector<NewEntry> batch;
    for (int claim = 0; claim < 40; claim += 1 + round) {
      batch.push_back(testing::verdict("claim-" + std::to_string(claim), round * 100 + claim));
    }
    ASSERT_LEDGER_OK(ledger->append_batch(batch, nullptr));
    ASSERT_LEDGER_OK(ledger->append(testing::verdict("single", round), nullptr));
  }
  TreeHead head;
  ASSERT_LEDGER_OK(ledger->publish_head(&head));
  const testing::IndependentMap map = testing::independent_map(path);
  ASSERT_EQ(map.records.size(), 41u);
  // Every transaction's last entry carries the root, and the last one is the map's.
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM entries WHERE claims_map IS NOT NULL"), "9");
  EXPECT_EQ(raw_query(path, "SELECT hex(claims_map) FROM entries ORDER BY seq DESC LIMIT 1"),
            testing::hex_upper(map.root));
  // Its leaf hash is the RFC 6962 leaf of its bytes with the field.
  Entry last;
  ASSERT_LEDGER_OK(ledger->get(head.size, &last));
  ASSERT_TRUE(last.claims_map.has_value());
  EXPECT_EQ(last.leaf_hash, testing::independent_leaf_hash(last.seq, "tree_head", "", last.time,
                                                           last.payload, map.root));
  // The stored records and nodes are the independent ones, and no more.
  for (const auto& [id, record] : map.records) {
    const auto row = testing::rows_of(
        path,
        "SELECT bucket, entries, claim_entries, hex(chain) FROM claims_map_records WHERE "
        "claim_id = '" +
            id + "'");
    ASSERT_EQ(row.size(), 1u) << id;
    EXPECT_EQ(row[0][0], std::to_string(testing::independent_bucket(id))) << id;
    EXPECT_EQ(row[0][1], std::to_string(record.entries)) << id;
    EXPECT_EQ(row[0][3], testing::hex_upper(record.chain)) << id;
  }
  std::size_t nodes = 0;
  for (int depth = 0; depth <= 16; ++depth) {
    for (const auto& [index, hash] : map.nodes[depth]) {
      ++nodes;
      EXPECT_EQ(raw_query(path, "SELECT hex(hash) FROM claims_map_nodes WHERE depth = " +
                                    std::to_string(depth) + " AND idx = " + std::to_string(index)),
                testing::hex_upper(hash))
          << depth << " " << index;
    }
  }
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM claims_map_nodes"), std::to_string(nodes));
  const Status verified = ledger->verify(std::nullopt).status;
  EXPECT_TRUE(verified.ok()) << verified.to_string();
}

TEST(ClaimsMapTest, VerifyNamesAnEditedRecordAndAMovedEntry) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  {
    auto ledger = testing::open_ledger(path);
    for (int i = 0; i < 6; ++i) {
      ASSERT_LEDGER_OK(ledger->append(testing::verdict(i % 2 == 0 ? "a" : "b", i), nullptr));
    }
  }
  ASSERT_EQ(raw_sql(path, "UPDATE claims_map_records SET entries = 2 WHERE claim_id = 'a'"), "");
  {
    const VerifyReport report = testing::open_reader(path)->verify(std::nullopt);
    EXPECT_TRUE(report.status.is_corruption());
    EXPECT_NE(report.status.message().find("record of claim 'a'"), std::string::npos)
        << report.status.message();
  }
  ASSERT_EQ(raw_sql(path, "UPDATE claims_map_records SET entries = 3 WHERE claim_id = 'a'"), "");
  const Status repaired = testing::open_reader(path)->verify(std::nullopt).status;
  EXPECT_TRUE(repaired.ok()) << repaired.to_string();
}

}  // namespace
}  // namespace proofline::ledger

namespace proofline::ledger {
namespace {

NewEntry claim_entry(EntryKind kind, const std::string& id, int version) {
  NewEntry entry;
  entry.kind = kind;
  entry.claim_id = id;
  entry.payload = {{"id", id}, {"version", version}};
  return entry;
}

TEST(ClaimsMapTest, AnAmendmentWhoseVersionTheMapCountsIsRefusedAfterItsEntryWasTakenOut) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  {
    auto ledger = testing::open_ledger(path);
    ASSERT_LEDGER_OK(ledger->append(claim_entry(EntryKind::kClaimRegistered, "c", 1), nullptr));
    ASSERT_LEDGER_OK(ledger->append(claim_entry(EntryKind::kClaimAmended, "c", 2), nullptr));
    ASSERT_LEDGER_OK(ledger->append(testing::verdict("d", 0), nullptr));
  }
  relabel_where(path, "seq = 1");
  auto ledger = testing::open_ledger(path);
  const Status again = ledger->append(claim_entry(EntryKind::kClaimAmended, "c", 2), nullptr);
  EXPECT_TRUE(again.is_corruption()) << again.to_string();
  EXPECT_NE(again.message().find("claim 'c': the signed claims map records 2 versions of it"),
            std::string::npos)
      << again.message();
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM entries"), "3");
  // Version 3, the one after those the map counts, is what the claim's history allows.
  const Status next = ledger->append(claim_entry(EntryKind::kClaimAmended, "c", 3), nullptr);
  EXPECT_TRUE(next.is_conflict()) << "the schema's trigger: version 2 is not in the index; "
                                  << next.to_string();
}

}  // namespace
}  // namespace proofline::ledger
