// The run loop itself (run_loop.h) over an in-process Executor whose outcomes each
// test scripts: what is skipped, started, judged, appended and counted, whatever
// executor ran the jobs. The verdicts are checked against the toy rule computed here
// (gain = last(y) / first(y), CONFIRMED iff gain >= 2) and against the ledger.

#include "src/orchestrator/run_loop.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <deque>
#include <functional>
#include <map>
#include <sstream>

#include "src/claims/claim.h"
#include "src/orchestrator/run_plan.h"
#include "src/orchestrator/verdict_recording.h"
#include "tests/orchestrator/test_support.h"
#include "tests/support/build_paths.h"
#include "tests/support/toy_claim.h"

namespace proofline::orchestrator {
namespace {

using claims::Claim;
using claims::claim_from_document;
using claims::Job;
using claims::plan_jobs;
using claims::PlanOptions;
using claims::VerdictRecord;
using nlohmann::json;
using testing::ScratchDirectory;

std::string agents_directory() {
  return std::string(proofline::test_paths::source_dir()) + "/tests/orchestrator/agents";
}

// The toy claim with `jobs` rebuilds of good.sh, told apart by their params.
Claim toy_claim(int jobs) {
  json document = test_support::toy_claim_document();
  for (int k = 0; k < jobs; ++k)
    document["rebuilds"].push_back({{"agent", "./good.sh"}, {"params", {{"k", k}}}});
  return claim_from_document(document, agents_directory() + "/toy-growth.json", agents_directory());
}

// What an agent of the toy protocol prints when its series ends at `last` (from 1).
std::string toy_result(double last) {
  std::ostringstream out;
  out << R"({"protocol": 1, "agent": {"name": "toy", "version": "1"},)"
      << R"( "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, )" << last
      << R"(]}}, "checks": []})";
  return out.str();
}

ProcessResult exited_with(const std::string& stdout_text) {
  ProcessResult run;
  run.termination = Termination::kExited;
  run.exit_code = 0;
  run.stdout_text = stdout_text;
  run.start_time = run.end_time = std::chrono::system_clock::now();
  return run;
}

// Outcomes scripted per job (by roster index), returned one per poll, in start
// order. It counts what the loop asks of it.
class ScriptedExecutor : public Executor {
 public:
  using Script = std::function<AgentOutcome(const Job&)>;
  explicit ScriptedExecutor(Script script, std::size_t capacity = 4)
      : script_(std::move(script)), capacity_(capacity) {}

  std::size_t capacity() const override { return capacity_; }
  void start(const ExecutorJob& job) override {
    started.push_back(job.job->roster_index);
    AgentOutcome outcome = script_(*job.job);
    outcome.ticket = job.ticket;
    queue_.push_back(std::move(outcome));
    most_outstanding = std::max(most_outstanding, queue_.size());
  }
  std::vector<AgentOutcome> poll(std::chrono::milliseconds, int) override {
    ++polls;
    if (on_poll) on_poll();
    std::vector<AgentOutcome> out;
    if (!queue_.empty()) {
      out.push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
    return out;
  }
  void cancel() override {
    cancelled += queue_.size();
    queue_.clear();
  }
  const char* progress_label() const override { return "scripted"; }

  std::vector<int> started;  // roster indices, in start order
  std::size_t most_outstanding = 0;
  std::size_t cancelled = 0;
  int polls = 0;
  std::function<void()> on_poll;

 private:
  Script script_;
  std::size_t capacity_;
  std::deque<AgentOutcome> queue_;
};

AgentOutcome measured(double last) {
  AgentOutcome outcome;
  outcome.ended = exited_with(toy_result(last));
  return outcome;
}

class RunLoopTest : public ::testing::Test {
 protected:
  RunLoopTest() {
    const ledger::Status status =
        ledger::Ledger::open(scratch_.file("ledger.db"), ledger::Options(), &ledger_);
    EXPECT_TRUE(status.ok()) << status.message();
  }

  std::vector<ClaimJobs> planned(const Claim& claim) {
    PlanOptions plan = plan_options_for_run(scratch_.path());
    plan.use_default_agent_directories = false;
    return {ClaimJobs{claim, plan_jobs(claim, 1, plan)}};
  }

  RunSummary run(const std::vector<ClaimJobs>& work, Executor& executor, bool force = false) {
    RunOptions options;
    options.force = force;
    options.on_job = [&](const Job&, const VerdictRecord& record, bool skipped) {
      (skipped ? skipped_seen_ : recorded_seen_).push_back(claims::to_string(record.verdict));
    };
    return run_claims(work, *ledger_, executor, options);
  }

  // Every verdict entry: (seq, payload).
  std::vector<std::pair<std::uint64_t, json>> verdicts() {
    std::vector<std::pair<std::uint64_t, json>> out;
    const ledger::Status read = ledger_->for_each([&](const ledger::Entry& entry) {
      if (entry.kind == ledger::EntryKind::kVerdict)
        out.emplace_back(entry.seq, entry.payload_json());
      return true;
    });
    EXPECT_TRUE(read.ok()) << read.to_string();
    return out;
  }

  // The rows of the ledger's lease table, read by SQLite itself.
  std::size_t leases_held() { return count_rows("SELECT count(*) FROM job_leases"); }
  std::size_t verdicts_on_disk() {
    return count_rows("SELECT count(*) FROM entries WHERE kind = 'verdict'");
  }
  // One count through a connection of its own: what another process would read now.
  std::size_t count_rows(const char* sql) {
    sqlite3* db = nullptr;
    std::size_t rows = 0;
    if (sqlite3_open_v2(scratch_.file("ledger.db").c_str(), &db, SQLITE_OPEN_READONLY, nullptr) ==
        SQLITE_OK) {
      sqlite3_stmt* count = nullptr;
      if (sqlite3_prepare_v2(db, sql, -1, &count, nullptr) == SQLITE_OK &&
          sqlite3_step(count) == SQLITE_ROW)
        rows = static_cast<std::size_t>(sqlite3_column_int64(count, 0));
      else
        ADD_FAILURE() << sqlite3_errmsg(db);
      sqlite3_finalize(count);
    }
    sqlite3_close(db);
    return rows;
  }

  ScratchDirectory scratch_;
  std::unique_ptr<ledger::Ledger> ledger_;
  std::vector<std::string> recorded_seen_;
  std::vector<std::string> skipped_seen_;
};

TEST_F(RunLoopTest, JudgesEachOutcomeWithTheFrozenRule) {
  const std::vector<double> lasts = {2.5, 1.5, 2.0, 0.5};
  const auto work = planned(toy_claim(static_cast<int>(lasts.size())));
  ScriptedExecutor executor([&](const Job& job) { return measured(lasts[job.roster_index]); });
  const RunSummary summary = run(work, executor);
  EXPECT_EQ(summary.planned, lasts.size());
  EXPECT_EQ(summary.recorded, lasts.size());
  EXPECT_EQ(summary.errors, 0u);
  const auto recorded = verdicts();
  ASSERT_EQ(recorded.size(), lasts.size());
  for (const auto& [seq, verdict] : recorded) {
    const double gain = lasts[verdict.at("roster_index").get<int>()] / 1.0;
    EXPECT_EQ(verdict.at("verdict"), gain >= 2 ? "CONFIRMED" : "BROKEN") << "gain " << gain;
    EXPECT_DOUBLE_EQ(verdict.at("lets").at("gain").get<double>(), gain);
  }
}

TEST_F(RunLoopTest, RecordedJobsAreSkippedWithoutStarting) {
  const auto work = planned(toy_claim(3));
  ScriptedExecutor first([](const Job&) { return measured(2.5); });
  run(work, first);
  ScriptedExecutor second([](const Job&) { return measured(2.5); });
  const RunSummary summary = run(work, second);
  EXPECT_TRUE(second.started.empty());
  EXPECT_EQ(summary.skipped, 3u);
  EXPECT_EQ(summary.recorded, 0u);
  EXPECT_EQ(skipped_seen_, (std::vector<std::string>(3, "CONFIRMED")));
  EXPECT_EQ(verdicts().size(), 3u);
}

TEST_F(RunLoopTest, ForceStartsRecordedJobsAndNamesTheVerdictEachRepeats) {
  const auto work = planned(toy_claim(2));
  ScriptedExecutor first([](const Job&) { return measured(2.5); });
  run(work, first);
  std::map<std::string, std::uint64_t> first_seq;  // by inputs_key
  for (const auto& [seq, verdict] : verdicts()) first_seq[verdict.at("inputs_key")] = seq;

  ScriptedExecutor forced([](const Job&) { return measured(1.5); });
  const RunSummary summary = run(work, forced, /*force=*/true);
  EXPECT_EQ(forced.started, (std::vector<int>{0, 1}));
  EXPECT_EQ(summary.skipped, 0u);
  EXPECT_EQ(summary.recorded, 2u);
  const auto recorded = verdicts();
  ASSERT_EQ(recorded.size(), 4u);
  for (std::size_t i = 2; i < 4; ++i) {
    const json& verdict = recorded[i].second;
    EXPECT_EQ(verdict.at("verdict"), "BROKEN");
    EXPECT_EQ(verdict.at("rerun_of"), first_seq.at(verdict.at("inputs_key")));
  }
}

// The priors of many claims come from one read of the whole ledger, of a few through
// the claim index (verdict_recording.h): both must be what prior_verdicts reads for
// each claim on its own through the index.
TEST_F(RunLoopTest, PriorsOfManyClaimsInOneReadAreEachClaimsOwn) {
  std::vector<ClaimJobs> work;
  std::vector<std::string> ids;
  for (int c = 0; c < 3; ++c) {
    json document = test_support::toy_claim_document("toy-" + std::to_string(c));
    for (int k = 0; k < 2; ++k)
      document["rebuilds"].push_back({{"agent", "./good.sh"}, {"params", {{"k", k}}}});
    const Claim claim =
        claim_from_document(document, agents_directory() + "/toy-growth.json", agents_directory());
    work.push_back(planned(claim).front());
    ids.push_back(claim.id);
  }
  // Claim 0: both jobs measured; claim 1: one measured, one ERROR; claim 2: nothing.
  work.pop_back();
  ScriptedExecutor executor([&](const Job& job) {
    if (job.claim_id == "toy-1" && job.roster_index == 1) {
      AgentOutcome outcome;
      outcome.ended = AgentError{"refused"};
      return outcome;
    }
    return measured(2.5);
  });
  run(work, executor);
  auto priors_of = [&](const std::vector<std::string>& of) {
    std::vector<PriorVerdicts> priors;
    EXPECT_TRUE(prior_verdicts_of(*ledger_, of, &priors).ok());
    return priors;
  };
  auto priors_alone = [&](const std::string& id) {
    PriorVerdicts priors;
    EXPECT_TRUE(prior_verdicts(*ledger_, id, &priors).ok());
    return priors;
  };
  auto expect_same = [&](const std::vector<std::string>& of) {
    const std::vector<PriorVerdicts> together = priors_of(of);
    ASSERT_EQ(together.size(), of.size());
    for (std::size_t i = 0; i < of.size(); ++i) {
      const PriorVerdicts alone = priors_alone(of[i]);
      ASSERT_EQ(together[i].size(), alone.size()) << of[i];
      for (const auto& [key, prior] : alone) {
        ASSERT_EQ(together[i].count(key), 1u) << of[i] << " " << key.second;
        const PriorVerdict& other = together[i].at(key);
        EXPECT_EQ(other.any, prior.any);
        EXPECT_EQ(other.measured, prior.measured);
        EXPECT_EQ(other.verdict, prior.verdict);
        EXPECT_EQ(other.seq, prior.seq);
      }
    }
  };
  std::uint64_t size = 0;
  ASSERT_TRUE(ledger_->size(&size).ok());
  ASSERT_GE(ids.size() * kEntriesPerClaimRead, size);  // one read of the whole ledger
  expect_same(ids);
  expect_same({"toy-1", "toy-0", "toy-1"});  // any order, an id twice
  EXPECT_EQ(priors_of(ids)[0].size(), 2u);
  EXPECT_EQ(priors_of(ids)[2].size(), 0u);
  // Independently, from each verdict entry's whole payload: what the priors must say.
  const std::vector<PriorVerdicts> priors = priors_of(ids);
  int checked = 0;
  for (const auto& [seq, payload] : verdicts()) {
    const std::size_t c = payload.at("claim_hash") == work[0].claim.hash ? 0 : 1;
    const auto key = std::make_pair(payload.at("claim_version").get<int>(),
                                    payload.at("inputs_key").get<std::string>());
    ASSERT_EQ(priors[c].count(key), 1u) << seq;
    const PriorVerdict& prior = priors[c].at(key);
    const bool measured = payload.at("verdict") != "ERROR";
    EXPECT_TRUE(prior.any);
    EXPECT_EQ(prior.measured, measured) << seq;
    if (measured) {
      EXPECT_EQ(prior.seq, seq);
      EXPECT_EQ(claims::to_string(prior.verdict), payload.at("verdict").get<std::string>());
    }
    ++checked;
  }
  EXPECT_EQ(checked, 4);
  // A ledger of more entries than its claims' reads cost: each claim through the index.
  const auto many = planned(toy_claim(static_cast<int>(kEntriesPerClaimRead) + 1));
  ScriptedExecutor more([](const Job&) { return measured(1.5); });
  run(many, more);
  ASSERT_TRUE(ledger_->size(&size).ok());
  ASSERT_LT(kEntriesPerClaimRead, size);
  expect_same({"toy-1"});
}

TEST_F(RunLoopTest, FailedStartIsAnErrorWithItsReasonAndIsRetriedOnRerun) {
  const auto work = planned(toy_claim(2));
  ScriptedExecutor executor([](const Job& job) {
    if (job.roster_index == 0) return measured(2.5);
    AgentOutcome outcome;
    outcome.ended = AgentError{"the batch system refused it"};
    return outcome;
  });
  const RunSummary summary = run(work, executor);
  EXPECT_EQ(summary.recorded, 2u);
  EXPECT_EQ(summary.errors, 1u);
  const auto recorded = verdicts();
  ASSERT_EQ(recorded.size(), 2u);
  for (const auto& [seq, verdict] : recorded) {
    if (verdict.at("roster_index") == 1) {
      EXPECT_EQ(verdict.at("verdict"), "ERROR");
      EXPECT_EQ(verdict.at("reason"), "the batch system refused it");
    }
  }
  // An ERROR is no measurement: the rerun starts that job alone.
  ScriptedExecutor rerun([](const Job&) { return measured(2.5); });
  const RunSummary second = run(work, rerun);
  EXPECT_EQ(rerun.started, (std::vector<int>{1}));
  EXPECT_EQ(second.skipped, 1u);
  EXPECT_EQ(second.recorded, 1u);
  EXPECT_EQ(second.errors, 0u);
}

TEST_F(RunLoopTest, JobWhoseAgentVanishedIsAnErrorWithoutStarting) {
  auto work = planned(toy_claim(2));
  work[0].jobs[1].problem = "the agent ./gone.sh is missing";
  ScriptedExecutor executor([](const Job&) { return measured(2.5); });
  const RunSummary summary = run(work, executor);
  EXPECT_EQ(executor.started, (std::vector<int>{0}));
  EXPECT_EQ(summary.recorded, 2u);
  EXPECT_EQ(summary.errors, 1u);
  for (const auto& [seq, verdict] : verdicts()) {
    const bool gone = verdict.at("roster_index") == 1;
    EXPECT_EQ(verdict.at("verdict"), gone ? "ERROR" : "CONFIRMED");
    if (gone) {
      EXPECT_EQ(verdict.at("reason"), "the agent ./gone.sh is missing");
    }
  }
}

TEST_F(RunLoopTest, NeverStartsMoreThanTheExecutorsCapacity) {
  const auto work = planned(toy_claim(7));
  ScriptedExecutor executor([](const Job&) { return measured(2.5); }, /*capacity=*/2);
  const RunSummary summary = run(work, executor);
  EXPECT_EQ(summary.recorded, 7u);
  EXPECT_EQ(executor.most_outstanding, 2u);
  EXPECT_EQ(executor.started, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
}

// Verdicts of jobs that finish close together wait for each other to share one commit;
// none is reported as recorded before it is in the ledger file, and none is left
// unrecorded at the end of the run.
TEST_F(RunLoopTest, EachVerdictIsOnDiskWhenItIsReportedAsRecorded) {
  const auto work = planned(toy_claim(7));
  ScriptedExecutor executor([](const Job&) { return measured(2.5); }, /*capacity=*/4);
  RunOptions options;
  options.jobs = 2;
  std::vector<std::size_t> on_disk;
  options.on_job = [&](const Job&, const VerdictRecord&, bool skipped) {
    if (!skipped) on_disk.push_back(verdicts_on_disk());
  };
  const RunSummary summary = run_claims(work, *ledger_, executor, options);
  EXPECT_EQ(summary.recorded, 7u);
  ASSERT_EQ(on_disk.size(), 7u);
  for (std::size_t i = 0; i < on_disk.size(); ++i)
    EXPECT_GE(on_disk[i], i + 1) << "verdict " << i + 1 << " reported before it was on disk";
  EXPECT_EQ(verdicts_on_disk(), 7u);
  EXPECT_EQ(leases_held(), 0u);
}

TEST_F(RunLoopTest, InterruptionCancelsWhatIsStartedAndRecordsNothingOfIt) {
  const auto work = planned(toy_claim(6));
  ScriptedExecutor executor([](const Job&) { return measured(2.5); }, /*capacity=*/3);
  // SIGTERM arrives while the second job's outcome is being collected.
  executor.on_poll = [&] {
    if (executor.polls == 2) ::kill(::getpid(), SIGTERM);
  };
  const RunSummary summary = run(work, executor);
  EXPECT_TRUE(summary.interrupted);
  EXPECT_EQ(summary.signal, SIGTERM);
  EXPECT_EQ(summary.recorded, verdicts().size());
  EXPECT_EQ(summary.recorded, 2u);
  EXPECT_EQ(executor.cancelled, 2u);  // started, never returned
  EXPECT_EQ(summary.not_run, 4u);     // those two and the two never started
  // Every lease is given back, those the run took ahead for jobs it never started too
  // (this process, alive, would hold them against any other run).
  EXPECT_EQ(leases_held(), 0u);
  // Their leases were given back: a rerun starts exactly the four.
  ScriptedExecutor rerun([](const Job&) { return measured(2.5); });
  const RunSummary second = run(work, rerun);
  EXPECT_EQ(rerun.started.size(), 4u);
  EXPECT_EQ(second.recorded, 4u);
}

TEST_F(RunLoopTest, OutcomeOfAnUnknownTicketIsNeverAppended) {
  const auto work = planned(toy_claim(1));
  // The executor reports the job twice: the second report is dropped.
  class Twice : public ScriptedExecutor {
   public:
    using ScriptedExecutor::ScriptedExecutor;
    void start(const ExecutorJob& job) override {
      ScriptedExecutor::start(job);
      ScriptedExecutor::start(job);
    }
  } twice([](const Job&) { return measured(2.5); });
  const RunSummary summary = run(work, twice);
  EXPECT_EQ(summary.recorded, 1u);
  EXPECT_EQ(verdicts().size(), 1u);
}

}  // namespace
}  // namespace proofline::orchestrator
