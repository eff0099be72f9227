// The integrity constraints of schema version 2 (ledger/schema.sql, "Integrity
// constraints (issue 12)"): enforced by the file itself, whoever appends, and
// checked by verify down to the text of every schema object.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "ledger/ledger.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using nlohmann::json;
using testing::open_ledger;
using testing::raw_query;
using testing::raw_sql;
using testing::TempDir;

NewEntry claim_entry(EntryKind kind, const std::string& id, int version, const std::string& rule) {
  return {kind, id, {{"id", id}, {"version", version}, {"hash", rule}, {"document", rule}}};
}

NewEntry verdict_entry(const std::string& id, int version, const std::string& key,
                       const std::string& verdict, json rerun_of = nullptr) {
  return {EntryKind::kVerdict,
          id,
          {{"claim_version", version},
           {"inputs_key", key},
           {"verdict", verdict},
           {"rerun_of", rerun_of}}};
}

std::uint64_t size_of(Ledger& ledger) {
  std::uint64_t size = 0;
  EXPECT_TRUE(ledger.Size(&size).ok());
  return size;
}

TEST(IntegrityConstraintsTest, ZeroByteLedgerIsRefusedNotRecreated) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  std::ofstream(path).close();  // truncated to nothing
  std::unique_ptr<Ledger> ledger;
  const Status status = Ledger::Open(path, Options{}, &ledger);
  EXPECT_TRUE(status.IsInvalidArgument()) << status.ToString();
  EXPECT_NE(status.message().find("0 bytes"), std::string::npos) << status.message();
  std::ifstream file(path, std::ios::ate);
  EXPECT_EQ(file.tellg(), 0) << "the empty file was written to";
}

TEST(IntegrityConstraintsTest, SecondRegistrationOfAnIdIsAConflict) {
  TempDir dir;
  auto ledger = open_ledger(dir.file("ledger.db"));
  ASSERT_LEDGER_OK(
      ledger->Append(claim_entry(EntryKind::kClaimRegistered, "c", 1, "rule-a"), nullptr));
  const Status status =
      ledger->Append(claim_entry(EntryKind::kClaimRegistered, "c", 1, "rule-b"), nullptr);
  EXPECT_TRUE(status.IsConflict()) << status.ToString();
  EXPECT_EQ(size_of(*ledger), 1u);
}

TEST(IntegrityConstraintsTest, AmendmentVersionsMustBeConsecutive) {
  TempDir dir;
  auto ledger = open_ledger(dir.file("ledger.db"));
  ASSERT_LEDGER_OK(ledger->Append(claim_entry(EntryKind::kClaimRegistered, "c", 1, "a"), nullptr));
  EXPECT_TRUE(ledger->Append(claim_entry(EntryKind::kClaimAmended, "c", 3, "b"), nullptr)
                  .IsConflict());  // a gap
  ASSERT_LEDGER_OK(ledger->Append(claim_entry(EntryKind::kClaimAmended, "c", 2, "b"), nullptr));
  EXPECT_TRUE(ledger->Append(claim_entry(EntryKind::kClaimAmended, "c", 2, "c"), nullptr)
                  .IsConflict());  // a duplicate
  EXPECT_TRUE(ledger->Append(claim_entry(EntryKind::kClaimAmended, "other", 1, "x"), nullptr)
                  .IsConflict());  // an amendment of nothing
  EXPECT_EQ(size_of(*ledger), 2u);
}

TEST(IntegrityConstraintsTest, OneDecisiveVerdictPerJobAndRerun) {
  TempDir dir;
  auto ledger = open_ledger(dir.file("ledger.db"));
  ASSERT_LEDGER_OK(ledger->Append(verdict_entry("c", 1, "k", "ERROR"), nullptr));
  ASSERT_LEDGER_OK(ledger->Append(verdict_entry("c", 1, "k", "ERROR"), nullptr));  // retried
  std::uint64_t first = 0;
  ASSERT_LEDGER_OK(ledger->Append(verdict_entry("c", 1, "k", "CONFIRMED"), &first));
  EXPECT_TRUE(ledger->Append(verdict_entry("c", 1, "k", "BROKEN"), nullptr).IsConflict());
  // A forced rerun names what it repeats; the same rerun twice is refused.
  ASSERT_LEDGER_OK(ledger->Append(verdict_entry("c", 1, "k", "BROKEN", first), nullptr));
  EXPECT_TRUE(ledger->Append(verdict_entry("c", 1, "k", "BROKEN", first), nullptr).IsConflict());
  // Other versions and keys are other jobs.
  ASSERT_LEDGER_OK(ledger->Append(verdict_entry("c", 2, "k", "CONFIRMED"), nullptr));
  ASSERT_LEDGER_OK(ledger->Append(verdict_entry("c", 1, "k2", "CONFIRMED"), nullptr));
  EXPECT_EQ(size_of(*ledger), 6u);
}

TEST(IntegrityConstraintsTest, ConstraintsHoldForAPlainSqliteWriterToo) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  { auto ledger = open_ledger(path); }
  const std::string insert =
      "INSERT INTO entries VALUES (%d, 'claim_registered', 'c', 't', "
      "'{\"id\":\"c\",\"version\":1}', zeroblob(32))";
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
    ASSERT_LEDGER_OK(ledger->Append(testing::verdict("c", 1), nullptr));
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
  const VerifyReport report = ledger->Verify();
  EXPECT_TRUE(report.status.IsCorruption()) << report.status.ToString();
  EXPECT_NE(report.status.message().find("entries_no_update"), std::string::npos)
      << report.status.message();
}

TEST(IntegrityConstraintsTest, VerifyFindsADroppedConstraint) {
  for (const char* object : {"INDEX claims_registered_once", "INDEX verdicts_decisive_once",
                             "TRIGGER claims_version_next"}) {
    TempDir dir;
    const std::string path = dir.file("ledger.db");
    { auto ledger = open_ledger(path); }
    ASSERT_EQ(raw_sql(path, std::string("DROP ") + object), "");
    auto ledger = testing::open_reader(path);
    const VerifyReport report = ledger->Verify();
    EXPECT_TRUE(report.status.IsCorruption()) << object;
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
  const Status status = Ledger::Open(path, Options{}, &ledger);
  EXPECT_TRUE(status.IsNotSupported()) << status.ToString();
  EXPECT_NE(status.message().find(path + ": ledger schema version 1 predates version 2"),
            std::string::npos)
      << status.message();
  EXPECT_EQ(status.message().find('\n'), std::string::npos);
}

TEST(IntegrityConstraintsTest, LeaseOfALiveHolderIsNotGrantedAndADeadOnesIs) {
  TempDir dir;
  const std::string path = dir.file("ledger.db");
  const JobKey job{"c", 1, "key"};
  // Another process takes the lease: while it lives, it holds the job.
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t holder = ::fork();
  if (holder == 0) {
    auto ledger = open_ledger(path);
    LeaseGrant grant;
    const bool taken = ledger->TakeJobLease(job, LeaseRequest{}, &grant).ok() &&
                       grant.outcome == LeaseGrant::Outcome::kTaken;
    const char byte = taken ? 'y' : 'n';
    (void)!::write(ready[1], &byte, 1);
    ::pause();
    ::_exit(0);
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ASSERT_EQ(byte, 'y');
  auto ledger = open_ledger(path);
  LeaseGrant grant;
  ASSERT_LEDGER_OK(ledger->TakeJobLease(job, LeaseRequest{}, &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kHeld);
  EXPECT_NE(grant.holder.find(std::to_string(holder)), std::string::npos) << grant.holder;

  ::kill(holder, SIGKILL);
  ::waitpid(holder, nullptr, 0);
  ASSERT_LEDGER_OK(ledger->TakeJobLease(job, LeaseRequest{}, &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kTaken) << "a dead holder keeps the job";
  ::close(ready[0]);
  ::close(ready[1]);
}

TEST(IntegrityConstraintsTest, LeaseIsRefusedOnceADecisiveVerdictIsRecorded) {
  TempDir dir;
  auto ledger = open_ledger(dir.file("ledger.db"));
  std::uint64_t seq = 0;
  ASSERT_LEDGER_OK(ledger->Append(verdict_entry("c", 1, "key", "BROKEN"), &seq));
  LeaseGrant grant;
  ASSERT_LEDGER_OK(ledger->TakeJobLease({"c", 1, "key"}, LeaseRequest{}, &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kDecided);
  EXPECT_EQ(grant.decided_seq, seq);
  LeaseRequest force;
  force.even_if_decided = true;
  ASSERT_LEDGER_OK(ledger->TakeJobLease({"c", 1, "key"}, force, &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kTaken);
  EXPECT_EQ(grant.decided_seq, seq);
  // The lease table is outside the Merkle log: the ledger still verifies.
  EXPECT_TRUE(ledger->Verify().status.ok());
}

}  // namespace
}  // namespace proofline::ledger
