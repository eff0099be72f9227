// The Slurm executor against a real cluster (scripts/slurm-local start gives one
// on this machine). Tests that need the cluster skip, saying why, without one, and
// fail instead when PROOFLINE_SLURM=1 promised it.

#include "src/orchestrator/slurm_executor.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <thread>

#include "src/common/error.h"
#include "src/orchestrator/runner.h"
#include "src/orchestrator/spool.h"
#include "tests/slurm/slurm_test_support.h"

namespace proofline::orchestrator {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using slurm_testing::agent;
using slurm_testing::planned;
using slurm_testing::run_tool;
using slurm_testing::ScratchDirectory;
using slurm_testing::toy_claim;

std::unique_ptr<ledger::Ledger> open_ledger(const std::string& path) {
  std::unique_ptr<ledger::Ledger> ledger;
  const ledger::Status status = ledger::Ledger::open(path, ledger::Options{}, &ledger);
  EXPECT_TRUE(status.ok()) << status.message();
  return ledger;
}

// Every verdict payload in the ledger, in order.
std::vector<json> verdicts(ledger::Ledger& ledger) {
  std::vector<json> out;
  const ledger::Status read = ledger.for_each([&](const ledger::Entry& entry) {
    if (entry.kind == ledger::EntryKind::kVerdict) out.push_back(entry.payload_json());
    return true;
  });
  EXPECT_TRUE(read.ok()) << read.to_string();
  return out;
}

// The part of a verdict that depends on what the agent reported and on the rule,
// not on where or when it ran.
json judged_part(const json& verdict) {
  json out = verdict;
  out.erase("provenance");
  out["agent_name"] = verdict["provenance"]["agent_name"];
  out["agent_version"] = verdict["provenance"]["agent_version"];
  out["exit_status"] = verdict["provenance"]["exit_status"];
  out["stderr_tail"] = verdict["provenance"]["stderr_tail"];
  return out;
}

class SlurmExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    PROOFLINE_REQUIRE_SLURM();
    slurm_.spool_directory = scratch_.file("spool");
    slurm_.poll_interval = std::chrono::milliseconds(200);
    slurm_.result_grace = std::chrono::milliseconds(1000);
    options_.timeout = std::chrono::seconds(60);
    options_.run_directory = scratch_.file("spool/run");
  }
  void TearDown() override {
    ::unsetenv("PROOFLINE_TEST_SLEEP");
    ::unsetenv("PROOFLINE_TEST_STARTED");
  }

  // One claim whose rebuilds are these test agents, run on Slurm into ledger_.
  RunSummary run_rebuilds(const std::string& id, const std::vector<std::string>& names) {
    std::vector<std::string> agents;
    for (const std::string& name : names) agents.push_back(agent(name));
    const std::vector<ClaimJobs> work = {
        planned(toy_claim(scratch_.path(), id, agents), scratch_.file("spool/run"))};
    ledger_ = open_ledger(scratch_.file("ledger.db"));
    return run_jobs_on_slurm(work, *ledger_, options_, slurm_);
  }

  // The verdict of each rebuild by roster index.
  std::map<int, std::string> verdicts_by_roster() {
    std::map<int, std::string> by_roster;
    for (const json& verdict : verdicts(*ledger_))
      by_roster[verdict["roster_index"].get<int>()] = verdict["verdict"].get<std::string>();
    return by_roster;
  }

  std::string slurm_id_of(const std::string& inputs_key) {
    const std::optional<Submission> submission =
        Spool(slurm_.spool_directory).read_submission(inputs_key);
    return submission ? submission->slurm_job_ids.back() : "";
  }

  // Runs `work`, one job, while `cancel` (on a thread of its own) scancels it, and
  // checks that the job is recorded as that cancellation's ERROR.
  void expect_recorded_as_cancelled(const std::vector<ClaimJobs>& work,
                                    const std::function<bool()>& cancel) {
    const std::string key = work[0].jobs[0].inputs_key;
    std::atomic<bool> cancelled{false};
    std::thread canceller([&] { cancelled = cancel(); });
    auto ledger = open_ledger(scratch_.file("ledger.db"));
    const RunSummary summary = run_jobs_on_slurm(work, *ledger, options_, slurm_);
    canceller.join();
    ASSERT_TRUE(cancelled);
    EXPECT_EQ(summary.errors, 1u);
    const std::vector<json> recorded = verdicts(*ledger);
    ASSERT_EQ(recorded.size(), 1u);
    EXPECT_EQ(recorded[0]["verdict"], claims::to_string(claims::Verdict::kError));
    EXPECT_EQ(recorded[0]["reason"], "Slurm job " + slurm_id_of(key) +
                                         " was cancelled (scancel) before the agent finished");
  }

  ScratchDirectory scratch_;
  SlurmOptions slurm_;
  RunOptions options_;
  std::unique_ptr<ledger::Ledger> ledger_;
};

TEST_F(SlurmExecutorTest, ToyClaimsGiveExactlyTheLocalExecutorsVerdicts) {
  const std::string run_dir = scratch_.file("spool/run");
  std::vector<ClaimJobs> work = {
      planned(toy_claim(scratch_.path(), "toy-growth", {agent("good.sh")}), run_dir),
      planned(toy_claim(scratch_.path(), "toy-many",
                        {agent("good.sh"), agent("weak.sh"), agent("failing.sh")},
                        {agent("skeptic.sh"), agent("garbage.sh"), agent("crash.sh")}),
              run_dir)};
  auto local_ledger = open_ledger(scratch_.file("local.db"));
  auto slurm_ledger = open_ledger(scratch_.file("slurm.db"));
  RunOptions local_options = options_;
  local_options.run_directory.clear();
  const RunSummary local = run_jobs(work, *local_ledger, local_options);
  const RunSummary slurm = run_jobs_on_slurm(work, *slurm_ledger, options_, slurm_);
  EXPECT_EQ(slurm.recorded, 7u);
  EXPECT_EQ(slurm.recorded, local.recorded);
  EXPECT_EQ(slurm.errors, local.errors);

  std::map<std::string, json> by_key;
  for (const json& verdict : verdicts(*local_ledger)) by_key[verdict["inputs_key"]] = verdict;
  const std::vector<json> from_slurm = verdicts(*slurm_ledger);
  ASSERT_EQ(from_slurm.size(), by_key.size());
  for (const json& verdict : from_slurm) {
    ASSERT_TRUE(by_key.count(verdict["inputs_key"])) << verdict.dump();
    EXPECT_EQ(judged_part(verdict), judged_part(by_key[verdict["inputs_key"]]));
  }
  // And what the toy rule says by hand: gain 2.5/1.0 >= 2, gain 3.0/2.0 < 2.
  std::map<std::string, std::string> verdict_of_agent;
  for (const json& verdict : from_slurm) {
    if (verdict["role"] == "rebuild") verdict_of_agent[verdict["agent"]] = verdict["verdict"];
  }
  EXPECT_EQ(verdict_of_agent[agent("good.sh")], claims::to_string(claims::Verdict::kConfirmed));
  EXPECT_EQ(verdict_of_agent[agent("weak.sh")], claims::to_string(claims::Verdict::kBroken));
  EXPECT_EQ(verdict_of_agent[agent("failing.sh")], claims::to_string(claims::Verdict::kError));
  // Both ran confined, and each verdict records the confinement the launcher on the
  // compute node reported, not what was asked for.
  for (const json& verdict : from_slurm) {
    const json& confinement = verdict["provenance"]["confinement"];
    EXPECT_EQ(confinement.value("root", ""), "allowlist") << verdict.dump();
    EXPECT_EQ(confinement["limits"],
              verdicts(*local_ledger)[0]["provenance"]["confinement"]["limits"]);
  }
}

TEST_F(SlurmExecutorTest, ScancelledJobIsRecordedAsErrorWithTheReason) {
  // sleepy.sh is driven through PROOFLINE_TEST_* variables and a file outside any
  // view, which a confined agent never gets: this test is about scheduling.
  options_.confine = false;
  const std::string started = scratch_.file("started");
  ::setenv("PROOFLINE_TEST_STARTED", started.c_str(), 1);
  ::setenv("PROOFLINE_TEST_SLEEP", "120", 1);
  std::vector<ClaimJobs> work = {planned(
      toy_claim(scratch_.path(), "toy-sleepy", {agent("sleepy.sh")}), scratch_.file("spool/run"))};
  const std::string key = work[0].jobs[0].inputs_key;
  expect_recorded_as_cancelled(work, [&] {
    for (int i = 0; i < 600 && !fs::exists(started); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string id = slurm_id_of(key);
    return !id.empty() && run_tool("scancel", {id}).exit_status() == 0;
  });
}

TEST_F(SlurmExecutorTest, RerunAfterAnInterruptionIngestsEachResultOnceAndSubmitsNothingTwice) {
  // sleepy.sh is driven through PROOFLINE_TEST_* variables and a file outside any
  // view, which a confined agent never gets: this test is about scheduling.
  options_.confine = false;
  ::setenv("PROOFLINE_TEST_SLEEP", "4", 1);
  std::vector<ClaimJobs> work = {
      planned(toy_claim(scratch_.path(), "toy-rerun",
                        {agent("good.sh"), agent("weak.sh"), agent("sleepy.sh")}),
              scratch_.file("spool/run"))};
  auto ledger = open_ledger(scratch_.file("ledger.db"));
  const Spool spool(slurm_.spool_directory);

  // The first run is interrupted as soon as all three jobs are submitted.
  std::thread interrupter([&] {
    for (int i = 0; i < 600; ++i) {
      bool all = true;
      for (const claims::Job& job : work[0].jobs)
        all = all && spool.read_submission(job.inputs_key);
      if (all) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(::getpid(), SIGINT);
  });
  const RunSummary first = run_jobs_on_slurm(work, *ledger, options_, slurm_);
  interrupter.join();
  ASSERT_TRUE(first.interrupted);
  EXPECT_EQ(first.recorded + first.not_run, 3u);

  // Let good.sh and weak.sh finish while no writer runs; then play a writer that
  // died between taking good.sh's result and appending its verdict.
  for (int i = 0; i < 600 && !(spool.read_result(work[0].jobs[0].inputs_key) ||
                               spool.ingested_result(work[0].jobs[0].inputs_key));
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  spool.take_result(work[0].jobs[0].inputs_key);

  const RunSummary second = run_jobs_on_slurm(work, *ledger, options_, slurm_);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(first.recorded + second.recorded, 3u);
  std::map<std::string, int> times_recorded;
  for (const json& verdict : verdicts(*ledger)) ++times_recorded[verdict["inputs_key"]];
  for (const claims::Job& job : work[0].jobs) {
    EXPECT_EQ(times_recorded[job.inputs_key], 1) << job.roster_label();
    EXPECT_EQ(spool.read_submission(job.inputs_key)->slurm_job_ids.size(), 1u)
        << job.roster_label() << " was submitted again";
  }

  const RunSummary third = run_jobs_on_slurm(work, *ledger, options_, slurm_);
  EXPECT_EQ(third.recorded, 0u);
  EXPECT_EQ(third.skipped, 3u);
  EXPECT_EQ(verdicts(*ledger).size(), 3u);
}

// Jobs go out as sbatch --array submissions of at most max_array_size tasks each,
// every task running its own job.
TEST_F(SlurmExecutorTest, JobsAreSubmittedAsArraysOfAtMostTheLimit) {
  slurm_.max_array_size = 2;
  const RunSummary summary =
      run_rebuilds("toy-arrays", {"good.sh", "good.sh", "weak.sh", "good.sh", "weak.sh"});
  EXPECT_EQ(summary.recorded, 5u);
  EXPECT_EQ(summary.errors, 0u);
  const std::vector<ArraySubmission> arrays = Spool(slurm_.spool_directory).array_submissions();
  ASSERT_EQ(arrays.size(), 3u);
  EXPECT_EQ(arrays[0].inputs_keys.size(), 2u);
  EXPECT_EQ(arrays[1].inputs_keys.size(), 2u);
  EXPECT_EQ(arrays[2].inputs_keys.size(), 1u);
  // good.sh's gain is 2.5, weak.sh's 1.5 (tests/slurm/agents): the toy rule's verdicts.
  EXPECT_EQ(
      verdicts_by_roster(),
      (std::map<int, std::string>{
          {0, "CONFIRMED"}, {1, "CONFIRMED"}, {2, "BROKEN"}, {3, "CONFIRMED"}, {4, "BROKEN"}}));
}

// Issue 24 §3: tasks of three jobs each, two tasks per array; every job still gets
// its own verdict, a crash or a failure staying that job's alone.
TEST_F(SlurmExecutorTest, PackedTasksJudgeEachJobOnItsOwn) {
  slurm_.max_array_size = 2;
  slurm_.jobs_per_task = 3;
  const RunSummary summary = run_rebuilds(
      "toy-packed",
      {"good.sh", "crash.sh", "weak.sh", "good.sh", "failing.sh", "good.sh", "weak.sh"});
  EXPECT_EQ(summary.recorded, 7u);
  EXPECT_EQ(summary.errors, 2u);
  const std::vector<ArraySubmission> arrays = Spool(slurm_.spool_directory).array_submissions();
  ASSERT_EQ(arrays.size(), 2u);  // 6 jobs in 2 tasks, then 1 job in 1 task
  EXPECT_EQ(arrays[0].inputs_keys.size(), 6u);
  EXPECT_EQ(arrays[0].task_count(), 2u);
  EXPECT_EQ(arrays[1].task_count(), 1u);
  for (const json& verdict : verdicts(*ledger_)) {
    if (verdict["verdict"] != "ERROR") {
      EXPECT_EQ(verdict["provenance"]["confinement"].value("root", ""), "allowlist");
    }
  }
  EXPECT_EQ(verdicts_by_roster(), (std::map<int, std::string>{{0, "CONFIRMED"},
                                                              {1, "ERROR"},
                                                              {2, "BROKEN"},
                                                              {3, "CONFIRMED"},
                                                              {4, "ERROR"},
                                                              {5, "CONFIRMED"},
                                                              {6, "BROKEN"}}));
}

// A packed task's job that outlives its time limit is that job's ERROR (timed out);
// the jobs before and after it in the same task are judged as usual.
TEST_F(SlurmExecutorTest, APackedJobsTimeOutIsThatJobsErrorAlone) {
  slurm_.jobs_per_task = 3;
  options_.timeout = std::chrono::seconds(2);
  options_.kill_grace = std::chrono::milliseconds(500);
  const RunSummary summary = run_rebuilds("toy-packed-timeout", {"good.sh", "hang.sh", "weak.sh"});
  EXPECT_EQ(summary.recorded, 3u);
  EXPECT_EQ(summary.errors, 1u);
  EXPECT_EQ(verdicts_by_roster(),
            (std::map<int, std::string>{{0, "CONFIRMED"}, {1, "ERROR"}, {2, "BROKEN"}}));
  for (const json& verdict : verdicts(*ledger_)) {
    EXPECT_EQ(verdict["provenance"]["confinement"].value("root", ""), "allowlist")
        << verdict.dump();
    if (verdict["verdict"] == "ERROR") {
      EXPECT_EQ(verdict["reason"].get<std::string>().rfind("timed out after 2", 0), 0u)
          << verdict.dump();
    }
  }
}

// scancel of a confined task while its batch launcher runs an agent: nothing is
// committed for that job, which is recorded as cancelled.
TEST_F(SlurmExecutorTest, ScancelOfAConfinedBatchCommitsNothingAndIsRecordedAsCancelled) {
  std::vector<ClaimJobs> work = {
      planned(toy_claim(scratch_.path(), "toy-cancel-confined", {agent("hang.sh")}),
              scratch_.file("spool/run"))};
  const std::string key = work[0].jobs[0].inputs_key;
  expect_recorded_as_cancelled(work, [&] {
    // The launcher makes results/.KEY.SLURMID before it starts the agent.
    for (int i = 0; i < 600; ++i) {
      std::error_code error;
      for (const auto& entry : fs::directory_iterator(slurm_.spool_directory + "/results", error)) {
        if (entry.path().filename().string().rfind("." + key + ".", 0) == 0) {
          std::this_thread::sleep_for(std::chrono::milliseconds(500));
          return run_tool("scancel", {slurm_id_of(key)}).exit_status() == 0;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  });
  const Spool spool(slurm_.spool_directory);
  EXPECT_FALSE(spool.read_result(key));
  EXPECT_FALSE(spool.ingested_result(key));
}

TEST_F(SlurmExecutorTest, UnknownPartitionIsRefusedBeforeAnythingIsSubmitted) {
  slurm_.partition = "no-such-partition";
  // Planned outside the spool, so that the spool's absence afterwards shows the
  // executor created nothing.
  std::vector<ClaimJobs> work = {
      planned(toy_claim(scratch_.path(), "toy", {agent("good.sh")}), scratch_.file("planned"))};
  auto ledger = open_ledger(scratch_.file("ledger.db"));
  try {
    run_jobs_on_slurm(work, *ledger, options_, slurm_);
    FAIL() << "an unknown partition was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("'no-such-partition'"), std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(fs::exists(slurm_.spool_directory));
  EXPECT_TRUE(verdicts(*ledger).empty());
}

// Marks the node DOWN under a running job (as a node failure does), so it ends
// NODE_FAIL; the executor submits it again and records the second attempt's verdict.
// Only on the cluster scripts/slurm-local made, never on a real one.
TEST_F(SlurmExecutorTest, JobOfAFailedNodeIsSubmittedAgain) {
  // sleepy.sh is driven through PROOFLINE_TEST_* variables and a file outside any
  // view, which a confined agent never gets: this test is about scheduling.
  options_.confine = false;
  const ProcessResult config = run_tool("scontrol", {"show", "config"});
  if (config.stdout_text.find("ClusterName             = proofline") == std::string::npos) {
    GTEST_SKIP() << "SKIPPED: downs a node, so it runs only on scripts/slurm-local's cluster";
  }
  const std::string started = scratch_.file("started");
  ::setenv("PROOFLINE_TEST_STARTED", started.c_str(), 1);
  ::setenv("PROOFLINE_TEST_SLEEP", "3", 1);
  std::vector<ClaimJobs> work = {planned(
      toy_claim(scratch_.path(), "toy-node", {agent("sleepy.sh")}), scratch_.file("spool/run"))};
  const std::string key = work[0].jobs[0].inputs_key;
  std::thread failer([&] {
    for (int i = 0; i < 600 && !fs::exists(started); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string node = slurm_testing::read_file("/proc/sys/kernel/hostname");
    const std::string name = node.substr(0, node.find_first_of(".\n"));
    run_tool("scontrol", {"update", "NodeName=" + name, "State=DOWN", "Reason=proofline-test"});
    std::this_thread::sleep_for(std::chrono::seconds(1));
    run_tool("scontrol", {"update", "NodeName=" + name, "State=RESUME"});
  });
  auto ledger = open_ledger(scratch_.file("ledger.db"));
  slurm_.max_retries = 1;
  const RunSummary summary = run_jobs_on_slurm(work, *ledger, options_, slurm_);
  failer.join();
  const std::vector<json> recorded = verdicts(*ledger);
  ASSERT_EQ(recorded.size(), 1u);
  EXPECT_EQ(recorded[0]["verdict"], claims::to_string(claims::Verdict::kConfirmed))
      << recorded[0]["reason"];
  EXPECT_EQ(Spool(slurm_.spool_directory).read_submission(key)->slurm_job_ids.size(), 2u);
  EXPECT_EQ(summary.errors, 0u);
}

// ---------------------------------------------------------------------------
// Without a cluster.

TEST(SlurmTimeLimitTest, MinutesRoundUpAndLeaveAMinuteForTheBatchScript) {
  using std::chrono::milliseconds;
  EXPECT_EQ(slurm_time_limit_minutes(milliseconds(0), milliseconds(2000)), 0);
  EXPECT_EQ(slurm_time_limit_minutes(milliseconds(1), milliseconds(0)), 2);
  EXPECT_EQ(slurm_time_limit_minutes(milliseconds(58000), milliseconds(2000)), 2);
  EXPECT_EQ(slurm_time_limit_minutes(milliseconds(58001), milliseconds(2000)), 3);
  EXPECT_EQ(slurm_time_limit_minutes(std::chrono::minutes(10), milliseconds(2000)), 12);
}

TEST(SlurmCheckTest, MissingSbatchIsAnErrorBeforeAnythingIsSubmitted) {
  ScratchDirectory scratch;
  const std::string saved_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", scratch.path().c_str(), 1);
  std::string message;
  try {
    check_slurm("");
  } catch (const EnvironmentError& error) {  // the machine lacks Slurm: exit 4, not bad input
    message = error.what();
  }
  ::setenv("PATH", saved_path.c_str(), 1);
  EXPECT_EQ(message, "--executor slurm: sbatch is not on PATH (is Slurm installed on this host?)");
}

TEST(SlurmCheckTest, ControllerThatDoesNotAnswerIsAnErrorBeforeAnythingIsSubmitted) {
  if (slurm_testing::on_path("scontrol").empty()) {
    GTEST_SKIP() << "SKIPPED: the Slurm client (scontrol) is not installed";
  }
  // A configuration whose controller port nobody listens on.
  ScratchDirectory scratch;
  const std::string conf = scratch.file("slurm.conf");
  slurm_testing::write_file(
      conf,
      "ClusterName=nobody\nSlurmctldHost=localhost\nSlurmctldPort=9\n"
      "MessageTimeout=2\nNodeName=localhost\nPartitionName=p Nodes=localhost\n");
  const char* saved = std::getenv("SLURM_CONF");
  const std::string saved_conf = saved ? saved : "";
  ::setenv("SLURM_CONF", conf.c_str(), 1);
  std::string message;
  try {
    check_slurm("");
  } catch (const EnvironmentError& error) {  // the machine lacks Slurm: exit 4, not bad input
    message = error.what();
  }
  if (saved) {
    ::setenv("SLURM_CONF", saved_conf.c_str(), 1);
  } else {
    ::unsetenv("SLURM_CONF");
  }
  EXPECT_EQ(
      message.rfind("--executor slurm: the Slurm controller does not answer: scontrol ping", 0), 0u)
      << message;
}

}  // namespace
}  // namespace proofline::orchestrator
