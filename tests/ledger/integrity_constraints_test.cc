// The integrity constraints of schema version 4 (src/ledger/schema.sql, "Integrity
// constraints"): enforced by the file itself, whoever appends, and checked by
// verify down to the text of every schema object. The rows written by hand here
// are what a hostile writer with SQLite and write access to the file can insert.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "src/ledger/job_leases.h"
#include "src/ledger/ledger.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using nlohmann::json;
using testing::leases_of;
using testing::open_ledger;
using testing::raw_query;
using testing::raw_sql;
using testing::request_for;
using testing::TempDir;

NewEntry claim_entry(EntryKind kind, const std::string& id, int version, const std::string& rule) {
  return {kind, id, {{"id", id}, {"version", version}, {"hash", rule}, {"document", rule}}};
}

NewEntry verdict_entry(const std::string& id, int version, const std::string& key,
                       const std::string& verdict, json rerun_of = nullptr) {
  return testing::job_verdict(id, version, key, verdict, rerun_of);
}

std::uint64_t size_of(Ledger& ledger) {
  std::uint64_t size = 0;
  EXPECT_TRUE(ledger.size(&size).ok());
  return size;
}

// A second process that takes `job`'s lease on the ledger at `path` and then lives
// until end() (or this object's end): a live holder on this host.
class LeaseHolder {
 public:
  LeaseHolder(const std::string& path, const JobKey& job) {
    int ready[2];
    if (::pipe(ready) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      auto ledger = open_ledger(path);
      auto leases = leases_of(*ledger);
      LeaseGrant grant;
      const bool taken = leases->take(job, request_for(job), &grant).ok() &&
                         grant.outcome == LeaseGrant::Outcome::kTaken;
      const char byte = taken ? 'y' : 'n';
      (void)!::write(ready[1], &byte, 1);
      ::pause();
      ::_exit(0);
    }
    char byte = 0;
    taken_ = pid_ > 0 && ::read(ready[0], &byte, 1) == 1 && byte == 'y';
    ::close(ready[0]);
    ::close(ready[1]);
  }
  ~LeaseHolder() { end(); }
  LeaseHolder(const LeaseHolder&) = delete;
  LeaseHolder& operator=(const LeaseHolder&) = delete;

  /// True once the holder has the lease.
  bool taken() const { return taken_; }
  pid_t pid() const { return pid_; }
  /// Kills the holder and waits for it: its lease is a dead process's from then on.
  void end() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  bool taken_ = false;
};

TEST(IntegrityConstraintsTest, ZeroByteLedgerIsRefusedNotRecreated) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  std::ofstream(path).close();  // truncated to nothing
  std::unique_ptr<Ledger> ledger;
  const Status status = Ledger::open(path, Options{}, &ledger);
  EXPECT_TRUE(status.is_invalid_argument()) << status.to_string();
  EXPECT_NE(status.message().find("0 bytes"), std::string::npos) << status.message();
  std::ifstream file(path, std::ios::ate);
  EXPECT_EQ(file.tellg(), 0) << "the empty file was written to";
}

TEST(IntegrityConstraintsTest, SecondRegistrationOfAnIdIsAConflict) {
  TempDir dir;
  auto ledger = open_ledger(dir.file("ledger.db"));
  ASSERT_LEDGER_OK(
      ledger->append(claim_entry(EntryKind::kClaimRegistered, "c", 1, "rule-a"), nullptr));
  const Status status =
      ledger->append(claim_entry(EntryKind::kClaimRegistered, "c", 1, "rule-b"), nullptr);
  EXPECT_TRUE(status.is_conflict()) << status.to_string();
  EXPECT_EQ(size_of(*ledger), 1u);
}

TEST(IntegrityConstraintsTest, AmendmentVersionsMustBeConsecutive) {
  TempDir dir;
  auto ledger = open_ledger(dir.file("ledger.db"));
  ASSERT_LEDGER_OK(ledger->append(claim_entry(EntryKind::kClaimRegistered, "c", 1, "a"), nullptr));
  EXPECT_TRUE(ledger->append(claim_entry(EntryKind::kClaimAmended, "c", 3, "b"), nullptr)
                  .is_conflict());  // a gap
  ASSERT_LEDGER_OK(ledger->append(claim_entry(EntryKind::kClaimAmended, "c", 2, "b"), nullptr));
  EXPECT_TRUE(ledger->append(claim_entry(EntryKind::kClaimAmended, "c", 2, "c"), nullptr)
                  .is_conflict());  // a duplicate
  EXPECT_TRUE(ledger->append(claim_entry(EntryKind::kClaimAmended, "other", 1, "x"), nullptr)
                  .is_conflict());  // an amendment of nothing
  EXPECT_EQ(size_of(*ledger), 2u);
}

TEST(IntegrityConstraintsTest, OneEntryPerClaimAndUniqueKey) {
  TempDir dir;
  auto ledger = open_ledger(dir.file("ledger.db"));
  ASSERT_LEDGER_OK(ledger->append(verdict_entry("c", 1, "k", "ERROR"), nullptr));
  ASSERT_LEDGER_OK(ledger->append(verdict_entry("c", 1, "k", "ERROR"), nullptr));  // no key
  std::uint64_t first = 0;
  ASSERT_LEDGER_OK(ledger->append(verdict_entry("c", 1, "k", "CONFIRMED"), &first));
  const Status second = ledger->append(verdict_entry("c", 1, "k", "BROKEN"), nullptr);
  EXPECT_TRUE(second.is_conflict()) << second.to_string();
  EXPECT_NE(second.message().find("UNIQUE constraint failed: entries.claim_id, entries.slot"),
            std::string::npos)
      << second.message();
  // A forced rerun names what it repeats; the same rerun twice is refused.
  ASSERT_LEDGER_OK(ledger->append(verdict_entry("c", 1, "k", "BROKEN", first), nullptr));
  EXPECT_TRUE(ledger->append(verdict_entry("c", 1, "k", "BROKEN", first), nullptr).is_conflict());
  // Other versions and keys are other jobs; the same key in another claim is another entry.
  ASSERT_LEDGER_OK(ledger->append(verdict_entry("c", 2, "k", "CONFIRMED"), nullptr));
  ASSERT_LEDGER_OK(ledger->append(verdict_entry("c", 1, "k2", "CONFIRMED"), nullptr));
  ASSERT_LEDGER_OK(ledger->append(verdict_entry("d", 1, "k", "CONFIRMED"), nullptr));
  EXPECT_EQ(size_of(*ledger), 7u);
}

TEST(IntegrityConstraintsTest, TheLedgerNeverReadsTheKeyFromThePayload) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  auto ledger = open_ledger(path);
  // Two decisive verdicts of one job that their writer keyed apart, and an ERROR
  // under a job's key: the ledger holds what it is given. Readers that judge
  // from verdicts check the keys against the payloads (src/claims/verdict_key.h).
  NewEntry apart = verdict_entry("c", 1, "k", "CONFIRMED");
  ASSERT_LEDGER_OK(ledger->append(apart, nullptr));
  apart.unique_key = UniqueKey{"something else"};
  ASSERT_LEDGER_OK(ledger->append(apart, nullptr));
  NewEntry error = verdict_entry("c", 1, "k2", "ERROR");
  error.unique_key = UniqueKey{"[1,\"k2\",null]"};
  ASSERT_LEDGER_OK(ledger->append(error, nullptr));
  EXPECT_EQ(raw_query(path,
                      "SELECT group_concat(quote(slot), ' ') FROM (SELECT slot FROM entries "
                      "ORDER BY seq)"),
            "'[1,\"k\",null]' 'something else' '[1,\"k2\",null]'");
  // Each entry reads back with its stored key.
  std::vector<std::optional<UniqueKey>> keys;
  ASSERT_LEDGER_OK(ledger->for_each([&](const Entry& entry) {
    keys.push_back(entry.unique_key);
    return true;
  }));
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_EQ(keys[1], std::optional<UniqueKey>(UniqueKey{"something else"}));
}

TEST(IntegrityConstraintsTest, AClaimEntryTakesNoKeyAndAnOverlongKeyIsRefused) {
  TempDir dir;
  auto ledger = open_ledger(dir.file("ledger.db"));
  NewEntry claim = claim_entry(EntryKind::kClaimRegistered, "c", 1, "rule");
  claim.unique_key = UniqueKey{"1"};
  EXPECT_TRUE(ledger->append(claim, nullptr).is_invalid_argument());
  NewEntry verdict = verdict_entry("c", 1, "k", "CONFIRMED");
  verdict.unique_key = UniqueKey{std::string(UniqueKey::kMaxBytes + 1, 'x')};
  EXPECT_TRUE(ledger->append(verdict, nullptr).is_invalid_argument());
  EXPECT_EQ(size_of(*ledger), 0u);
}

TEST(IntegrityConstraintsTest, ConstraintsHoldForAPlainSqliteWriterToo) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  { auto ledger = open_ledger(path); }
  const std::string insert =
      "INSERT INTO entries VALUES (%d, 'claim_registered', 'c', 't', "
      "'{\"id\":\"c\",\"version\":1}', zeroblob(32), 1, NULL)";
  char sql[256];
  std::snprintf(sql, sizeof sql, insert.c_str(), 0);
  EXPECT_EQ(raw_sql(path, sql), "");
  std::snprintf(sql, sizeof sql, insert.c_str(), 1);
  EXPECT_NE(raw_sql(path, sql), "");
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM entries"), "1");
}

TEST(IntegrityConstraintsTest, VerifyFindsATriggerNeuteredThroughWritableSchema) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  {
    auto ledger = open_ledger(path);
    ASSERT_LEDGER_OK(ledger->append(testing::verdict("c", 1), nullptr));
  }
  // Same name, no body: a check of the names alone passes this.
  ASSERT_EQ(raw_sql(path,
                    "PRAGMA writable_schema = ON; UPDATE sqlite_master SET sql = 'CREATE TRIGGER "
                    "entries_no_update BEFORE UPDATE ON entries WHEN 0 BEGIN SELECT 1; END' WHERE "
                    "name = 'entries_no_update'; PRAGMA writable_schema = OFF;"),
            "");
  // The neutered trigger lets an UPDATE through (this one changes nothing hashed).
  EXPECT_EQ(raw_sql(path, "UPDATE entries SET claim_id = claim_id"), "");
  auto ledger = testing::open_reader(path);
  const VerifyReport report = ledger->verify();
  EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
  EXPECT_NE(report.status.message().find("entries_no_update"), std::string::npos)
      << report.status.message();
}

// Rows the table's CHECK (or, for a slot that dodges it, the index or trigger)
// refuses, written by hand: a claim entry's slot is its payload's version; any
// other entry's is text (the writer's key) or NULL, and a tree head's NULL.
TEST(IntegrityConstraintsTest, ASlotTheFileRefusesIsRefusedForAPlainSqliteWriter) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  { auto ledger = open_ledger(path); }
  const auto insert = [&](int seq, const char* kind, const char* claim, const char* payload,
                          const char* slot) {
    return raw_sql(path, "INSERT INTO entries VALUES (" + std::to_string(seq) + ", '" + kind +
                             "', '" + claim + "', 't', '" + payload + "', zeroblob(32), " + slot +
                             ", NULL)");
  };
  const char* decisive =
      R"({"claim_version":1,"inputs_key":"k","rerun_of":null,"verdict":"BROKEN"})";
  ASSERT_EQ(insert(0, "claim_registered", "c", R"({"id":"c","version":1})", "1"), "");
  struct Case {
    const char* what;
    const char* kind;
    const char* claim;
    const char* payload;
    const char* slot;
  } const refused[] = {
      {"a registration whose slot is not 1", "claim_registered", "d", R"({"id":"d","version":1})",
       "2"},
      {"a registration of version 2 with slot 1", "claim_registered", "d",
       R"({"id":"d","version":2})", "1"},
      {"a registration naming another claim id", "claim_registered", "d",
       R"({"id":"x","version":1})", "1"},
      {"an amendment whose slot is not its version", "claim_amended", "c",
       R"({"id":"c","version":3})", "2"},
      {"an amendment with a text slot", "claim_amended", "c", R"({"id":"c","version":2})", "'2'"},
      {"a verdict with an integer slot", "verdict", "c", decisive, "-2"},
      {"a verdict with a real slot", "verdict", "c", decisive, "1.5"},
      {"a verdict with a blob slot", "verdict", "c", decisive, "x'00'"},
      {"a tree head with a slot", "tree_head", "", R"({"root":"00","size":1})", "'1'"},
  };
  for (const Case& row : refused) {
    EXPECT_NE(insert(1, row.kind, row.claim, row.payload, row.slot), "") << row.what;
  }
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM entries"), "1");
  // Text or NULL slots of verdicts are accepted whatever the payload, once per text.
  EXPECT_EQ(insert(1, "verdict", "c", decisive, R"('[1,"k",null]')"), "");
  EXPECT_NE(insert(2, "verdict", "c", decisive, R"('[1,"k",null]')"), "");
  EXPECT_EQ(insert(2, "verdict", "c", decisive, "NULL"), "");
  EXPECT_EQ(insert(3, "verdict", "c", R"({"verdict":"BROKEN"})", "NULL"), "");
  EXPECT_EQ(insert(4, "claim_amended", "c", R"({"id":"c","version":2})", "2"), "");
}

TEST(IntegrityConstraintsTest, AClaimEntryWithoutAnIntegerVersionIsAOneLineConflict) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  auto ledger = open_ledger(path);
  const Status status =
      ledger->append({EntryKind::kClaimRegistered, "c", {{"id", "c"}, {"version", "1"}}}, nullptr);
  EXPECT_TRUE(status.is_conflict()) << status.to_string();
  EXPECT_EQ(status.message().rfind(path + ": ", 0), 0u) << status.message();
  EXPECT_NE(status.message().find("slot_matches_payload"), std::string::npos) << status.message();
  EXPECT_EQ(status.message().find('\n'), std::string::npos) << status.message();
  EXPECT_EQ(size_of(*ledger), 0u);
}

TEST(IntegrityConstraintsTest, VerifyFindsACheckRemovedThroughWritableSchema) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  {
    auto ledger = open_ledger(path);
    ASSERT_LEDGER_OK(
        ledger->append(claim_entry(EntryKind::kClaimRegistered, "c", 1, "rule"), nullptr));
  }
  // The entries table without its CHECK: a slot that disagrees with its payload
  // then gets in (a second registration of c, under slot 7), with a leaf hash
  // that matches it, so that only the schema gives it away.
  ASSERT_EQ(raw_sql(path,
                    "PRAGMA writable_schema = ON; UPDATE sqlite_master SET sql = substr(sql, 1, "
                    "instr(sql, ',' || char(10) || '  -- A NULL result') - 1) || char(10) || ')' "
                    "WHERE name = 'entries'; PRAGMA writable_schema = OFF;"),
            "");
  const std::string payload = R"({"id":"c","version":1})";
  const std::string leaf =
      to_hex(testing::independent_leaf_hash(1, "claim_registered", "c", "t", payload));
  ASSERT_EQ(raw_sql(path, "INSERT INTO entries VALUES (1, 'claim_registered', 'c', 't', '" +
                              payload + "', x'" + leaf + "', 7, NULL)"),
            "");
  EXPECT_EQ(raw_query(path, "SELECT count(*) FROM entries WHERE kind = 'claim_registered'"), "2");
  auto ledger = testing::open_reader(path);
  const VerifyReport report = ledger->verify();
  EXPECT_TRUE(report.status.is_corruption()) << report.status.to_string();
  EXPECT_NE(report.status.message().find("table entries differs"), std::string::npos)
      << report.status.message();
}

TEST(IntegrityConstraintsTest, VerifyFindsADroppedConstraint) {
  for (const char* object : {"INDEX entries_by_claim_slot", "TRIGGER claims_version_next"}) {
    TempDir dir;
    const std::string path = dir.file("ledger.db");
    { auto ledger = open_ledger(path); }
    ASSERT_EQ(raw_sql(path, std::string("DROP ") + object), "");
    auto ledger = testing::open_reader(path);
    const VerifyReport report = ledger->verify();
    EXPECT_TRUE(report.status.is_corruption()) << object;
    EXPECT_NE(
        report.status.message().find(std::string(object).substr(std::string(object).find(' ') + 1)),
        std::string::npos)
        << report.status.message();
  }
}

TEST(IntegrityConstraintsTest, SchemaVersionOneIsRefusedWithOneLine) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  { auto ledger = open_ledger(path); }
  ASSERT_EQ(raw_sql(path, "UPDATE meta SET value = '1' WHERE key = 'schema_version'"), "");
  std::unique_ptr<Ledger> ledger;
  const Status status = Ledger::open(path, Options{}, &ledger);
  EXPECT_TRUE(status.is_not_supported()) << status.to_string();
  EXPECT_NE(status.message().find(path + ": ledger schema version 1 predates version 2"),
            std::string::npos)
      << status.message();
  EXPECT_EQ(status.message().find('\n'), std::string::npos);
}

// take_many: one transaction, each job granted what take() would grant it alone.
TEST(IntegrityConstraintsTest, LeasesTakenTogetherAreEachDecidedAsOneTakenAlone) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  const JobKey held{"c", 1, "held"}, decided{"c", 1, "decided"}, free{"c", 1, "free"};
  LeaseHolder holder(path, held);
  ASSERT_TRUE(holder.taken());
  auto ledger = open_ledger(path);
  std::uint64_t decided_seq = 0;
  ASSERT_LEDGER_OK(
      ledger->append(testing::job_verdict("c", 1, "decided", "CONFIRMED"), &decided_seq));
  auto leases = leases_of(*ledger);
  std::vector<LeaseGrant> grants;
  // Requests and jobs must pair up: refused, and nothing taken.
  EXPECT_TRUE(leases->take_many({free}, {}, &grants).is_invalid_argument());
  EXPECT_EQ(testing::raw_query(path, "SELECT count(*) FROM job_leases"), "1");
  ASSERT_LEDGER_OK(leases->take_many({held, decided, free},
                                     {request_for(held), request_for(decided), request_for(free)},
                                     &grants));
  ASSERT_EQ(grants.size(), 3u);
  EXPECT_EQ(grants[0].outcome, LeaseGrant::Outcome::kHeld);
  EXPECT_NE(grants[0].holder.find(std::to_string(holder.pid())), std::string::npos)
      << grants[0].holder;
  EXPECT_EQ(grants[1].outcome, LeaseGrant::Outcome::kDecided);
  EXPECT_EQ(grants[1].decided_seq, decided_seq);
  EXPECT_EQ(grants[2].outcome, LeaseGrant::Outcome::kTaken);
  // The holder's lease and this process's one on `free`; none on the decided job.
  EXPECT_EQ(testing::raw_query(path,
                               "SELECT group_concat(inputs_key, ',') FROM (SELECT "
                               "inputs_key FROM job_leases ORDER BY inputs_key)"),
            "free,held");
}

TEST(IntegrityConstraintsTest, LeaseOfALiveHolderIsNotGrantedAndADeadOnesIs) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  const JobKey job{"c", 1, "key"};
  // Another process takes the lease: while it lives, it holds the job.
  LeaseHolder holder(path, job);
  ASSERT_TRUE(holder.taken());
  auto ledger = open_ledger(path);
  auto leases = leases_of(*ledger);
  LeaseGrant grant;
  ASSERT_LEDGER_OK(leases->take(job, request_for(job), &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kHeld);
  EXPECT_NE(grant.holder.find(std::to_string(holder.pid())), std::string::npos) << grant.holder;

  holder.end();
  ASSERT_LEDGER_OK(leases->take(job, request_for(job), &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kTaken) << "a dead holder keeps the job";
}

TEST(IntegrityConstraintsTest, LeaseIsRefusedOnceADecisiveVerdictIsRecorded) {
  TempDir dir;
  auto ledger = open_ledger(dir.file("ledger.db"));
  auto leases = leases_of(*ledger);
  const JobKey job{"c", 1, "key"};
  std::uint64_t seq = 0;
  ASSERT_LEDGER_OK(ledger->append(verdict_entry("c", 1, "key", "ERROR"), nullptr));
  LeaseGrant grant;
  ASSERT_LEDGER_OK(leases->take(job, request_for(job), &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kTaken) << "an ERROR decides nothing";
  ASSERT_LEDGER_OK(leases->release(job));
  ASSERT_LEDGER_OK(ledger->append(verdict_entry("c", 1, "key", "BROKEN"), &seq));
  ASSERT_LEDGER_OK(leases->take(job, request_for(job), &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kDecided);
  EXPECT_EQ(grant.decided_seq, seq);
  LeaseRequest force = request_for(job);
  force.even_if_decided = true;
  ASSERT_LEDGER_OK(leases->take(job, force, &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kTaken);
  EXPECT_EQ(grant.decided_seq, seq);
  // Without a prefix no entry decides the job.
  ASSERT_LEDGER_OK(leases->take(job, LeaseRequest{}, &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kTaken);
  EXPECT_EQ(grant.decided_seq, std::nullopt);
  // The lease table is outside the Merkle log: the ledger still verifies.
  EXPECT_TRUE(ledger->verify().status.ok());
}

TEST(IntegrityConstraintsTest, JobLeasesOfAReadOnlyLedgerAreRefused) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  { auto ledger = open_ledger(path); }
  auto reader = testing::open_reader(path);
  std::unique_ptr<JobLeases> leases;
  const Status status = JobLeases::open(*reader, &leases);
  EXPECT_TRUE(status.is_invalid_argument()) << status.to_string();
  EXPECT_EQ(leases, nullptr);
}

}  // namespace
}  // namespace proofline::ledger
