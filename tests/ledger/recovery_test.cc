// Crash recovery, after LevelDB's recovery_test: a child process appends in a
// loop and is killed with SIGKILL at a random moment; afterwards the file passes
// SQLite's integrity check, the ledger verifies, every acknowledged append is
// there, and every batch is either whole or absent.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <thread>

#include "src/ledger/job_leases.h"
#include "src/ledger/ledger.h"
#include "src/ledger/note.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

constexpr int kTrials = 50;
constexpr int kBatchSize = 5;

// The child: appends batches and single entries until killed, writing the
// first seq of each acknowledged append to `acks` (a pipe) after it returns.
[[noreturn]] void append_until_killed(const std::string& path, int trial, int acks) {
  std::unique_ptr<Ledger> ledger;
  if (!Ledger::open(path, Options(), &ledger).ok()) ::_exit(3);
  for (int round = 0;; ++round) {
    std::vector<NewEntry> batch;
    const int size = round % 2 == 0 ? kBatchSize : 1;
    for (int i = 0; i < size; ++i) {
      NewEntry entry = testing::verdict("trial-" + std::to_string(trial), i);
      entry.payload["batch"] = std::to_string(trial) + "/" + std::to_string(round);
      entry.payload["batch_size"] = size;
      batch.push_back(std::move(entry));
    }
    std::vector<std::uint64_t> seqs;
    if (!ledger->append_batch(batch, &seqs).ok()) ::_exit(4);
    const std::uint64_t first = seqs.front();
    if (::write(acks, &first, sizeof first) != sizeof first) ::_exit(5);
  }
}

// Forks a child running `child` (which appends until killed, writing the first seq of
// each acknowledged append to the file descriptor it is given), SIGKILLs it at a random
// moment within `max_delay_us` once it has acknowledged its first append, and returns
// what it acknowledged. A failure is recorded if the child cannot be started or stops
// by itself.
std::vector<std::uint64_t> acknowledged_before_sigkill(const std::function<void(int)>& child,
                                                       std::mt19937& random, int max_delay_us) {
  std::vector<std::uint64_t> acknowledged;
  int pipe_ends[2];
  if (::pipe(pipe_ends) != 0) {
    ADD_FAILURE() << "pipe failed";
    return acknowledged;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    ADD_FAILURE() << "fork failed";
    return acknowledged;
  }
  if (pid == 0) {
    ::close(pipe_ends[0]);
    child(pipe_ends[1]);
    ::_exit(7);  // the child appends until killed
  }
  ::close(pipe_ends[1]);
  std::uint64_t seq = 0;
  if (::read(pipe_ends[0], &seq, sizeof seq) == sizeof seq) acknowledged.push_back(seq);
  std::this_thread::sleep_for(std::chrono::microseconds(random() % max_delay_us));
  EXPECT_EQ(::kill(pid, SIGKILL), 0);
  int wait_status = 0;
  EXPECT_EQ(::waitpid(pid, &wait_status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(wait_status)) << "the child stopped by itself, status " << wait_status;
  while (::read(pipe_ends[0], &seq, sizeof seq) == sizeof seq) acknowledged.push_back(seq);
  ::close(pipe_ends[0]);
  return acknowledged;
}

TEST(RecoveryTest, SigkillAtRandomPointsLeavesEveryEntryWholeOrAbsent) {
  testing::TempDir dir(/*prefer_memory=*/true);
  const std::string path = dir.file("proofline.db");
  testing::open_ledger(path);  // created before the first child
  std::mt19937 random(20261213);
  std::set<std::uint64_t> acknowledged;  // over all trials
  for (int trial = 0; trial < kTrials; ++trial) {
    // Kill at a random moment once the child is inside its append loop.
    const std::vector<std::uint64_t> acknowledged_now = acknowledged_before_sigkill(
        [&](int acks) { append_until_killed(path, trial, acks); }, random, 2000);

    ASSERT_EQ(testing::raw_query(path, "PRAGMA integrity_check"), "ok") << "trial " << trial;
    auto ledger = testing::open_reader(path);
    ASSERT_TRUE(ledger);
    const VerifyReport report = ledger->verify();
    ASSERT_TRUE(report.status.ok()) << "trial " << trial << ": " << report.status.to_string();

    std::map<std::string, std::pair<int, int>> batches;  // batch -> (entries seen, size)
    ASSERT_LEDGER_OK(ledger->for_each([&](const Entry& entry) {
      const nlohmann::json payload = entry.payload_json();
      auto& [seen, size] = batches[payload["batch"].get<std::string>()];
      ++seen;
      size = payload["batch_size"].get<int>();
      return true;
    }));
    for (const auto& [batch, counts] : batches) {
      EXPECT_EQ(counts.first, counts.second) << "batch " << batch << " is partly present";
    }
    for (std::uint64_t seq : acknowledged_now) {
      Entry entry;
      EXPECT_TRUE(ledger->get(seq, &entry).ok()) << "acknowledged entry " << seq << " was lost";
      acknowledged.insert(seq);
    }
  }
  EXPECT_GE(acknowledged.size(), static_cast<std::size_t>(kTrials));
  std::cout << acknowledged.size() << " appends acknowledged over " << kTrials << " trials\n";
}

constexpr int kGroupSize = 4;

// The child of the group-commit trials: leases kGroupSize jobs, then records their
// verdicts in one signed transaction (JobLeases::append_verdicts_releasing), until
// killed, writing the first seq of each acknowledged group to `acks`.
[[noreturn]] void record_groups_until_killed(const std::string& path,
                                             std::shared_ptr<note::Signer> key, int trial,
                                             int acks) {
  std::unique_ptr<Ledger> ledger;
  if (!Ledger::open(path, testing::signed_by(std::move(key)), &ledger).ok()) ::_exit(3);
  std::unique_ptr<JobLeases> leases;
  if (!JobLeases::open(*ledger, &leases).ok()) ::_exit(3);
  for (int round = 0;; ++round) {
    std::vector<JobVerdict> group;
    for (int i = 0; i < kGroupSize; ++i) {
      const std::string group_name = std::to_string(trial) + "/" + std::to_string(round);
      const JobKey job{"group-claim", 1, group_name + "/" + std::to_string(i)};
      LeaseGrant grant;
      LeaseRequest request;
      request.decided_key_prefix = testing::job_prefix(1, job.inputs_key);
      if (!leases->take(job, request, &grant).ok()) ::_exit(4);
      NewEntry verdict = testing::job_verdict(job.claim_id, 1, job.inputs_key, "CONFIRMED");
      verdict.payload["group"] = group_name;
      group.push_back({job, std::move(verdict)});
    }
    std::vector<std::uint64_t> seqs;
    if (!leases->append_verdicts_releasing(group, &seqs).ok()) ::_exit(5);
    const std::uint64_t first = seqs.front();
    if (::write(acks, &first, sizeof first) != sizeof first) ::_exit(6);
  }
}

// Group commit under SIGKILL: every group of verdicts is whole or absent, with its
// signed checkpoint; an acknowledged group is never lost; a recorded job's lease is
// never left behind.
TEST(RecoveryTest, SigkillDuringGroupCommitsLosesNoAcknowledgedVerdict) {
  testing::TempDir dir(/*prefer_memory=*/true);
  const std::string path = dir.file("proofline.db");
  auto key = testing::new_key();
  testing::open_ledger(path, testing::signed_by(key));
  std::mt19937 random(20261222);
  std::size_t acknowledged = 0;
  for (int trial = 0; trial < kTrials / 2; ++trial) {
    const std::vector<std::uint64_t> acknowledged_now = acknowledged_before_sigkill(
        [&](int acks) { record_groups_until_killed(path, key, trial, acks); }, random, 3000);

    ASSERT_EQ(testing::raw_query(path, "PRAGMA integrity_check"), "ok") << "trial " << trial;
    Options options;
    options.read_only = true;
    options.verifier = std::make_shared<note::Verifier>(key->verifier());
    auto ledger = testing::open_ledger(path, options);
    ASSERT_TRUE(ledger);
    const VerifyReport report = ledger->verify();
    ASSERT_TRUE(report.status.ok()) << "trial " << trial << ": " << report.status.to_string();
    std::map<std::string, int> groups;
    ASSERT_LEDGER_OK(ledger->for_each([&](const Entry& entry) {
      ++groups[entry.payload_json()["group"].get<std::string>()];
      return true;
    }));
    for (const auto& [group, seen] : groups) {
      EXPECT_EQ(seen, kGroupSize) << "group " << group << " is partly present";
      EXPECT_EQ(testing::raw_query(path, "SELECT count(*) FROM job_leases WHERE inputs_key LIKE '" +
                                             group + "/%'"),
                "0")
          << "a recorded job of group " << group << " kept its lease";
    }
    for (std::uint64_t seq : acknowledged_now) {
      Entry entry;
      EXPECT_TRUE(ledger->get(seq, &entry).ok()) << "acknowledged verdict " << seq << " was lost";
    }
    acknowledged += acknowledged_now.size();
  }
  EXPECT_GE(acknowledged, static_cast<std::size_t>(kTrials / 2));
}

}  // namespace
}  // namespace proofline::ledger
