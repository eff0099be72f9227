// The end of a job in one transaction (JobLeases::append_verdict_releasing) and the
// indexed lookup of a job's decisive verdict that JobLeases::take makes: all or
// nothing under a refused verdict, a wrong job and a full disk; the lookup finds
// exactly the job's own verdicts, whatever its key spells; and the append's
// cached trust in its own checkpoints does not let a forged one through.
#include <gtest/gtest.h>

#include "src/ledger/checkpoint.h"
#include "src/ledger/job_leases.h"
#include "src/ledger/ledger.h"
#include "src/ledger/merkle.h"
#include "src/ledger/note.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using nlohmann::json;
using testing::leases_of;
using testing::new_key;
using testing::request_for;
using testing::signed_by;
using testing::TempDir;

NewEntry job_verdict(const JobKey& job, const std::string& verdict, json rerun_of = nullptr) {
  return testing::job_verdict(job.claim_id, job.claim_version, job.inputs_key, verdict, rerun_of);
}

std::string leases_in(const std::string& path) {
  return testing::raw_query(path, "SELECT count(*) FROM job_leases");
}

std::string checkpoints_in(const std::string& path) {
  return testing::raw_query(path, "SELECT count(*) FROM checkpoints");
}

std::uint64_t size_of(Ledger& ledger) {
  std::uint64_t size = 0;
  EXPECT_TRUE(ledger.size(&size).ok());
  return size;
}

void take(JobLeases& leases, const JobKey& job, bool force = false) {
  LeaseRequest request = request_for(job);
  request.even_if_decided = force;
  LeaseGrant grant;
  ASSERT_LEDGER_OK(leases.take(job, request, &grant));
  ASSERT_EQ(grant.outcome, LeaseGrant::Outcome::kTaken);
}

TEST(JobEndTest, VerdictIsAppendedSignedAndTheLeaseReleasedTogether) {
  TempDir dir;
  const std::string path = dir.file("l.db");
  auto key = new_key();
  auto ledger = testing::open_ledger(path, signed_by(key));
  auto leases = leases_of(*ledger);
  const JobKey job{"c", 1, "k"};
  take(*leases, job);
  ASSERT_EQ(leases_in(path), "1");
  std::uint64_t seq = 99;
  ASSERT_LEDGER_OK(leases->append_verdict_releasing(job, job_verdict(job, "CONFIRMED"), &seq));
  EXPECT_EQ(seq, 0u);
  EXPECT_EQ(leases_in(path), "0");
  Entry entry;
  ASSERT_LEDGER_OK(ledger->get(0, &entry));
  EXPECT_EQ(entry.payload_json()["verdict"], "CONFIRMED");
  // The checkpoint signed in the same transaction covers the verdict.
  StoredCheckpoint latest;
  ASSERT_LEDGER_OK(ledger->check_latest_checkpoint(&latest));
  EXPECT_EQ(latest.size, 1u);
  EXPECT_EQ(latest.root, merkle::root(std::vector<Hash>{entry.leaf_hash}));
  // The job is decided now: nobody is granted it again.
  LeaseGrant grant;
  ASSERT_LEDGER_OK(leases->take(job, request_for(job), &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kDecided);
  EXPECT_EQ(grant.decided_seq, 0u);
  EXPECT_TRUE(ledger->verify().status.ok());
}

TEST(JobEndTest, VerdictOfAnotherJobIsRefusedAndNothingIsWritten) {
  TempDir dir;
  const std::string path = dir.file("l.db");
  auto ledger = testing::open_ledger(path, signed_by(new_key()));
  auto leases = leases_of(*ledger);
  const JobKey job{"c", 1, "k"};
  take(*leases, job);
  const std::string checkpoints = checkpoints_in(path);
  for (const NewEntry& wrong :
       {job_verdict({"c", 1, "other"}, "CONFIRMED"), job_verdict({"c", 2, "k"}, "CONFIRMED"),
        job_verdict({"d", 1, "k"}, "CONFIRMED"),
        NewEntry{EntryKind::kVerdict, "c", {{"verdict", "CONFIRMED"}}}}) {
    const Status status = leases->append_verdict_releasing(job, wrong, nullptr);
    EXPECT_TRUE(status.is_invalid_argument()) << status.to_string();
    EXPECT_NE(status.message().find("the job's"), std::string::npos) << status.message();
  }
  EXPECT_EQ(size_of(*ledger), 0u);
  EXPECT_EQ(leases_in(path), "1");
  EXPECT_EQ(checkpoints_in(path), checkpoints);
}

TEST(JobEndTest, VerdictRefusedByTheSchemaLeavesTheLeaseHeldAndNothingWritten) {
  TempDir dir;
  const std::string path = dir.file("l.db");
  auto ledger = testing::open_ledger(path, signed_by(new_key()));
  auto leases = leases_of(*ledger);
  const JobKey job{"c", 1, "k"};
  std::uint64_t first = 0;
  ASSERT_LEDGER_OK(ledger->append(job_verdict(job, "CONFIRMED"), &first));
  // A forced run that forgets to name what it repeats is a second decisive
  // verdict of the same job and rerun: entries_by_claim_slot refuses it.
  take(*leases, job, /*force=*/true);
  const std::string checkpoints = checkpoints_in(path);
  const Status status = leases->append_verdict_releasing(job, job_verdict(job, "BROKEN"), nullptr);
  EXPECT_TRUE(status.is_conflict()) << status.to_string();
  EXPECT_EQ(size_of(*ledger), 1u);
  EXPECT_EQ(leases_in(path), "1") << "the release is undone with the verdict";
  EXPECT_EQ(checkpoints_in(path), checkpoints);
  // Named as a rerun, it is recorded and the lease is given back.
  std::uint64_t rerun = 0;
  ASSERT_LEDGER_OK(
      leases->append_verdict_releasing(job, job_verdict(job, "BROKEN", first), &rerun));
  EXPECT_EQ(rerun, 1u);
  EXPECT_EQ(leases_in(path), "0");
  EXPECT_TRUE(ledger->verify().status.ok());
}

TEST(JobEndTest, FullDiskLeavesTheLeaseHeldAndTheLedgerUnchanged) {
  TempDir dir;
  const std::string path = dir.file("l.db");
  auto key = new_key();
  const JobKey job{"c", 1, "k"};
  {
    auto ledger = testing::open_ledger(path, signed_by(key));
    ASSERT_LEDGER_OK(ledger->append(testing::verdict("c", 0), nullptr));
    take(*leases_of(*ledger), job);
  }
  Options capped = signed_by(key);
  capped.max_page_count = std::stoll(testing::raw_query(path, "PRAGMA page_count")) + 1;
  auto ledger = testing::open_ledger(path, capped);
  auto leases = leases_of(*ledger);
  NewEntry big = job_verdict(job, "CONFIRMED");
  big.payload["padding"] = std::string(200000, 'p');
  const Status status = leases->append_verdict_releasing(job, big, nullptr);
  EXPECT_TRUE(status.is_io_error()) << status.to_string();
  EXPECT_NE(status.message().find("full"), std::string::npos) << status.message();
  leases.reset();
  ledger.reset();
  auto reader = testing::open_ledger(path, signed_by(key));
  EXPECT_EQ(size_of(*reader), 1u);
  EXPECT_EQ(leases_in(path), "1");
  EXPECT_TRUE(reader->verify().status.ok());
  EXPECT_EQ(testing::raw_query(path, "PRAGMA integrity_check"), "ok");
}

// Group commit: jobs that finished together end in one transaction, with one
// signed checkpoint over all of them; a verdict the schema refuses refuses the
// group, and then nothing is written and every lease is still held.
TEST(JobEndTest, VerdictsOfJobsThatFinishedTogetherAreOneSignedTransaction) {
  TempDir dir;
  const std::string path = dir.file("l.db");
  auto key = new_key();
  auto ledger = testing::open_ledger(path, signed_by(key));
  auto leases = leases_of(*ledger);
  std::vector<JobVerdict> group;
  for (const char* inputs : {"k1", "k2", "k3"}) {
    const JobKey job{"c", 1, inputs};
    take(*leases, job);
    group.push_back({job, job_verdict(job, "CONFIRMED")});
  }
  ASSERT_EQ(leases_in(path), "3");
  std::vector<std::uint64_t> seqs;
  ASSERT_LEDGER_OK(leases->append_verdicts_releasing(group, &seqs));
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(leases_in(path), "0");
  EXPECT_EQ(checkpoints_in(path), "1");
  std::vector<Hash> leaves;
  for (std::uint64_t seq : seqs) {
    Entry entry;
    ASSERT_LEDGER_OK(ledger->get(seq, &entry));
    EXPECT_EQ(entry.payload_json()["inputs_key"], group[seq].job.inputs_key);
    leaves.push_back(entry.leaf_hash);
  }
  StoredCheckpoint latest;
  ASSERT_LEDGER_OK(ledger->check_latest_checkpoint(&latest));
  EXPECT_EQ(latest.size, 3u);
  EXPECT_EQ(latest.root, merkle::root(leaves));

  // k2 is decided now; a group holding a second decisive verdict of it is refused whole.
  std::vector<JobVerdict> again;
  for (const char* inputs : {"k4", "k2"}) {
    const JobKey job{"c", 1, inputs};
    take(*leases, job, /*force=*/true);
    again.push_back({job, job_verdict(job, "BROKEN")});
  }
  EXPECT_TRUE(leases->append_verdicts_releasing(again, &seqs).is_conflict());
  EXPECT_EQ(size_of(*ledger), 3u);
  EXPECT_EQ(leases_in(path), "2");
  EXPECT_EQ(checkpoints_in(path), "1");
  // A verdict of another job than its lease's is refused before anything is written.
  std::vector<JobVerdict> wrong = {{JobKey{"c", 1, "k4"}, job_verdict(JobKey{"c", 1, "k5"}, "OK")}};
  EXPECT_TRUE(leases->append_verdicts_releasing(wrong, &seqs).is_invalid_argument());
  EXPECT_EQ(size_of(*ledger), 3u);
  EXPECT_TRUE(ledger->verify().status.ok());
}

TEST(JobEndTest, LeaseLookupFindsExactlyTheJobsOwnDecisiveVerdicts) {
  TempDir dir;
  auto ledger = testing::open_ledger(dir.file("l.db"));
  auto leases = leases_of(*ledger);
  // Neighbours of job {c, 1, "k"} in the index's key order, none of them its own.
  for (const JobKey& other : {JobKey{"c", 10, "k"}, JobKey{"c", 1, "k2"}, JobKey{"c", 1, "k\""},
                              JobKey{"c", 2, "k"}, JobKey{"d", 1, "k"}, JobKey{"c", 1, "j"}}) {
    ASSERT_LEDGER_OK(ledger->append(job_verdict(other, "CONFIRMED"), nullptr));
  }
  ASSERT_LEDGER_OK(ledger->append(job_verdict({"c", 1, "k"}, "ERROR"), nullptr));
  LeaseGrant grant;
  ASSERT_LEDGER_OK(leases->take({"c", 1, "k"}, request_for(JobKey{"c", 1, "k"}), &grant));
  EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kTaken);
  EXPECT_FALSE(grant.decided_seq.has_value());

  // A key that canonical JSON escapes (quote, backslash, control character) and
  // one outside ASCII are found as stored; the latest rerun is the one reported.
  for (const std::string& key : {std::string("q\"b\\s\n\x01"), std::string("\xc3\xa9t\xc3\xa9")}) {
    const JobKey job{"c", 3, key};
    std::uint64_t first = 0;
    std::uint64_t rerun = 0;
    ASSERT_LEDGER_OK(ledger->append(job_verdict(job, "CONFIRMED"), &first));
    ASSERT_LEDGER_OK(leases->take(job, request_for(job), &grant));
    EXPECT_EQ(grant.outcome, LeaseGrant::Outcome::kDecided) << key;
    EXPECT_EQ(grant.decided_seq, first) << key;
    ASSERT_LEDGER_OK(ledger->append(job_verdict(job, "BROKEN", first), &rerun));
    ASSERT_LEDGER_OK(leases->take(job, request_for(job), &grant));
    EXPECT_EQ(grant.decided_seq, rerun) << key;
  }
}

TEST(JobEndTest, CheckpointForgedAfterThisWritersOwnAppendIsStillRefused) {
  TempDir dir;
  const std::string path = dir.file("l.db");
  auto key = new_key();
  auto ledger = testing::open_ledger(path, signed_by(key));
  auto leases = leases_of(*ledger);
  ASSERT_LEDGER_OK(ledger->append(testing::verdict("c", 0), nullptr));
  Entry entry;
  ASSERT_LEDGER_OK(ledger->get(0, &entry));
  // Same size and root as the checkpoint this writer just signed, another key.
  const Hash root = merkle::root(std::vector<Hash>{entry.leaf_hash});
  const std::string forged = sign_checkpoint(*new_key(key->name), 1, root);
  ASSERT_EQ(
      testing::raw_sql(path, "INSERT INTO checkpoints (size, root, note, time) VALUES (1, X'" +
                                 to_hex(root) + "', '" + forged + "', 'now')"),
      "");
  // The writer that trusts its own note does not trust these bytes.
  const Status status = ledger->append(testing::verdict("c", 1), nullptr);
  EXPECT_TRUE(status.is_corruption()) << status.to_string();
  EXPECT_EQ(size_of(*ledger), 1u);
}

}  // namespace
}  // namespace proofline::ledger
