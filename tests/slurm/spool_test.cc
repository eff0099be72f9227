// The spool and its batch script, without a cluster: the script is run directly
// with SLURM_JOB_ID set, as slurmd would run it.

#include "src/orchestrator/spool.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <map>
#include <thread>

#include "src/common/error.h"
#include "src/common/sha256.h"
#include "src/sandbox/sandbox.h"
#include "tests/slurm/slurm_test_support.h"

namespace proofline::orchestrator {
namespace {

namespace fs = std::filesystem;
using slurm_testing::agent;
using slurm_testing::read_file;
using slurm_testing::ScratchDirectory;
using slurm_testing::write_file;

const std::string kKey = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";

ProcessSpec batch_spec(const Spool& spool, const std::string& agent_path, long timeout_ms = 0,
                       long grace_ms = 500) {
  ProcessSpec spec;
  spec.executable = spool.batch_script_path();
  spec.arguments = {spool.directory(), kKey, agent_path, std::to_string(timeout_ms),
                    std::to_string(grace_ms)};
  spec.working_directory = spool.directory();
  spec.timeout = std::chrono::seconds(60);
  return spec;
}

// Runs the batch script as Slurm job `job_id` and returns how the script ended.
ProcessResult run_batch(const Spool& spool, const std::string& agent_path, int job_id,
                        long timeout_ms = 0) {
  ::setenv("SLURM_JOB_ID", std::to_string(job_id).c_str(), 1);
  const ProcessResult result = run_process(batch_spec(spool, agent_path, timeout_ms));
  ::unsetenv("SLURM_JOB_ID");
  return result;
}

// Runs the batch script as task `task` of an array, Slurm job `job_id`.
ProcessResult run_array_task(const Spool& spool, const std::string& manifest, int job_id, int task,
                             int jobs_per_task = 1, long timeout_ms = 0) {
  ProcessSpec spec;
  spec.executable = spool.batch_script_path();
  spec.arguments = {spool.directory(),          "--array", manifest,
                    std::to_string(timeout_ms), "500",     std::to_string(jobs_per_task)};
  spec.working_directory = spool.directory();
  spec.timeout = std::chrono::seconds(60);
  ::setenv("SLURM_JOB_ID", std::to_string(job_id).c_str(), 1);
  ::setenv("SLURM_ARRAY_TASK_ID", std::to_string(task).c_str(), 1);
  const ProcessResult result = run_process(spec);
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::unsetenv("SLURM_JOB_ID");
  return result;
}

// What the local executor's process runner reports for the same agent.
ProcessResult run_locally(const std::string& agent_path, const std::string& directory) {
  write_file(directory + "/job.json", R"({"protocol": 1})");
  ProcessSpec spec;
  spec.executable = agent_path;
  spec.arguments = {"--job", directory + "/job.json"};
  spec.working_directory = directory;
  return run_process(spec);
}

class SpoolTest : public ::testing::Test {
 protected:
  SpoolTest() : spool_(scratch_.file("spool")) {
    spool_.write_job_document(kKey, {{"protocol", 1}, {"job_id", kKey}});
  }
  ScratchDirectory scratch_;
  Spool spool_;
};

TEST_F(SpoolTest, CommittedResultHoldsWhatTheLocalExecutorCaptures) {
  ASSERT_EQ(run_batch(spool_, agent("good.sh"), 41).exit_status(), 0);
  const std::optional<SpoolResult> result = spool_.read_result(kKey);
  ASSERT_TRUE(result);
  fs::create_directory(scratch_.file("local"));
  const ProcessResult local = run_locally(agent("good.sh"), scratch_.file("local"));
  EXPECT_EQ(result->run.termination, local.termination);
  EXPECT_EQ(result->run.exit_status(), local.exit_status());
  EXPECT_EQ(result->run.stdout_text, local.stdout_text);
  EXPECT_EQ(result->run.stderr_tail, local.stderr_tail);
  EXPECT_EQ(result->slurm_job_id, 41);
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  EXPECT_EQ(result->host, host);
  EXPECT_LE(result->run.start_time, result->run.end_time);
}

TEST_F(SpoolTest, AgentRunsInAFreshWorkingDirectoryHoldingItsJobDocument) {
  // good.sh exits 65 unless ./job.json is in its working directory.
  ASSERT_EQ(run_batch(spool_, agent("good.sh"), 7).exit_status(), 0);
  EXPECT_EQ(spool_.read_result(kKey)->run.exit_status(), 0);
  EXPECT_EQ(read_file(spool_.directory() + "/jobs/" + kKey + "/work.7/job.json"),
            read_file(spool_.job_document_path(kKey)));
}

TEST_F(SpoolTest, NonZeroExitIsKeptAsTheExitCode) {
  run_batch(spool_, agent("failing.sh"), 1);
  const SpoolResult result = *spool_.read_result(kKey);
  EXPECT_EQ(result.run.termination, Termination::kExited);
  EXPECT_EQ(result.run.exit_code, 3);
  EXPECT_NE(result.run.stderr_tail.find("could not converge"), std::string::npos);
}

TEST_F(SpoolTest, DeathBySignalIsReportedAsSignaled) {
  run_batch(spool_, agent("crash.sh"), 1);
  const SpoolResult result = *spool_.read_result(kKey);
  EXPECT_EQ(result.run.termination, Termination::kSignaled);
  EXPECT_EQ(result.run.signal, SIGSEGV);
}

TEST_F(SpoolTest, TimeLimitStopsTheAgentAndIsReportedAsTimedOut) {
  ::setenv("PROOFLINE_TEST_SLEEP", "30", 1);
  const auto begin = std::chrono::steady_clock::now();
  run_batch(spool_, agent("sleepy.sh"), 1, /*timeout_ms=*/300);
  const auto took = std::chrono::steady_clock::now() - begin;
  ::unsetenv("PROOFLINE_TEST_SLEEP");
  const SpoolResult result = *spool_.read_result(kKey);
  EXPECT_EQ(result.run.termination, Termination::kTimedOut);
  EXPECT_EQ(result.run.timeout, std::chrono::milliseconds(300));
  EXPECT_GE(result.run.wall_time, std::chrono::milliseconds(300));
  EXPECT_LT(took, std::chrono::seconds(10));
}

TEST_F(SpoolTest, StdoutBeyondTheLimitIsAnOutputLimit) {
  run_batch(spool_, agent("good.sh"), 1);
  EXPECT_EQ(spool_.read_result(kKey, /*stdout_limit=*/10)->run.termination,
            Termination::kOutputLimit);
  EXPECT_EQ(spool_.read_result(kKey, /*stdout_limit=*/10)->run.stdout_text.size(), 10u);
}

TEST_F(SpoolTest, ResultIsInvisibleWhileTheAgentRuns) {
  const std::string started = scratch_.file("started");
  ::setenv("PROOFLINE_TEST_STARTED", started.c_str(), 1);
  ::setenv("PROOFLINE_TEST_SLEEP", "3", 1);  // ample time to look, even on a loaded machine
  ::setenv("SLURM_JOB_ID", "5", 1);
  ProcessSet set;
  set.start(batch_spec(spool_, agent("sleepy.sh")));
  ::unsetenv("SLURM_JOB_ID");
  ::unsetenv("PROOFLINE_TEST_SLEEP");
  ::unsetenv("PROOFLINE_TEST_STARTED");
  while (!fs::exists(started) && set.size() > 0 &&
         set.wait(std::chrono::milliseconds(20)).empty()) {
  }
  ASSERT_TRUE(fs::exists(started));
  EXPECT_FALSE(spool_.read_result(kKey));
  EXPECT_TRUE(spool_.committed_keys().empty());
  while (set.size() > 0) set.wait(std::chrono::milliseconds(100));
  EXPECT_TRUE(spool_.read_result(kKey));
  EXPECT_EQ(spool_.committed_keys(), std::vector<std::string>{kKey});
}

// What slurmd does on scancel: SIGTERM to every process of the job.
TEST_F(SpoolTest, SignalledBatchScriptCommitsNothing) {
  const std::string started = scratch_.file("started");
  ::setenv("PROOFLINE_TEST_STARTED", started.c_str(), 1);
  ::setenv("PROOFLINE_TEST_SLEEP", "30", 1);
  ::setenv("SLURM_JOB_ID", "9", 1);
  ProcessSet set;
  set.start(batch_spec(spool_, agent("sleepy.sh"), /*timeout_ms=*/60000));
  ::unsetenv("SLURM_JOB_ID");
  ::unsetenv("PROOFLINE_TEST_SLEEP");
  ::unsetenv("PROOFLINE_TEST_STARTED");
  while (!fs::exists(started) && set.wait(std::chrono::milliseconds(20)).empty()) {
  }
  ASSERT_TRUE(fs::exists(started));
  // The batch script, timeout and the agent: every process whose command line names
  // this test's spool (the agent's does through --job), found through /proc.
  std::vector<pid_t> job_processes;
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string command = read_file(entry.path().string() + "/cmdline");
    std::replace(command.begin(), command.end(), '\0', ' ');
    if (command.find(spool_.directory() + "/") != std::string::npos) {
      job_processes.push_back(static_cast<pid_t>(std::stol(name)));
    }
  }
  ASSERT_GE(job_processes.size(), 3u);
  for (pid_t pid : job_processes) ::kill(pid, SIGTERM);
  std::vector<std::pair<ProcessSet::Id, ProcessResult>> done;
  while (done.empty()) done = set.wait(std::chrono::seconds(20));
  EXPECT_EQ(done.front().second.exit_status(), 143);
  EXPECT_FALSE(spool_.read_result(kKey));
  EXPECT_FALSE(fs::exists(spool_.directory() + "/results/." + kKey + ".9"));
}

TEST_F(SpoolTest, LaterAttemptDoesNotReplaceACommittedResult) {
  run_batch(spool_, agent("good.sh"), 1);
  EXPECT_EQ(run_batch(spool_, agent("failing.sh"), 2).exit_status(), 0);
  const SpoolResult result = *spool_.read_result(kKey);
  EXPECT_EQ(result.slurm_job_id, 1);
  EXPECT_EQ(result.run.exit_code, 0);
  EXPECT_FALSE(fs::exists(spool_.directory() + "/results/." + kKey + ".2"));
}

TEST_F(SpoolTest, TakingAResultMovesItSoItIsTakenOnce) {
  run_batch(spool_, agent("good.sh"), 3);
  const std::optional<SpoolResult> first = spool_.take_result(kKey);
  ASSERT_TRUE(first);
  EXPECT_FALSE(spool_.take_result(kKey));
  EXPECT_FALSE(spool_.read_result(kKey));
  const std::optional<SpoolResult> kept = spool_.ingested_result(kKey);
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->slurm_job_id, 3);
  EXPECT_EQ(kept->run.stdout_text, first->run.stdout_text);
}

TEST_F(SpoolTest, EachKeysAttemptsAreTheTasksOfTheArraysThatRanIt) {
  const std::string other(64, 'e');
  EXPECT_FALSE(spool_.read_submission(kKey));
  // Written out of order: the attempts are ordered by submission time.
  spool_.write_array_submission(ArraySubmission{"proofline-b", 15, 2000, {other, kKey}});
  spool_.write_array_submission(ArraySubmission{"proofline-a", 12, 1000, {kKey}});
  const std::optional<Submission> read = spool_.read_submission(kKey);
  ASSERT_TRUE(read);
  EXPECT_EQ(read->slurm_job_ids, (std::vector<std::string>{"12_0", "15_1"}));
  EXPECT_EQ(spool_.read_submission(other)->slurm_job_ids, (std::vector<std::string>{"15_0"}));
  const std::vector<ArraySubmission> arrays = spool_.array_submissions();
  ASSERT_EQ(arrays.size(), 2u);
  EXPECT_EQ(arrays[0].name, "proofline-a");
  EXPECT_EQ(arrays[1].inputs_keys, (std::vector<std::string>{other, kKey}));
}

// An array task finds its key on line SLURM_ARRAY_TASK_ID + 1 of the manifest and
// its agent beside its job document, and leaves the same result as the one-job form.
TEST_F(SpoolTest, ArrayTaskRunsTheKeyOnItsManifestLine) {
  const std::string other(64, 'e');
  spool_.stage_job(other, {{"protocol", 1}, {"job_id", other}}, agent("failing.sh"));
  spool_.stage_job(kKey, {{"protocol", 1}, {"job_id", kKey}}, agent("good.sh"));
  const std::string manifest = spool_.write_manifest("proofline-test", {other, kKey});
  spool_.flush();
  const ProcessResult script = run_array_task(spool_, manifest, 41, 1);
  EXPECT_EQ(script.exit_status(), 0) << script.stderr_tail;
  EXPECT_FALSE(spool_.read_result(other));
  const std::optional<SpoolResult> result = spool_.read_result(kKey);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->slurm_job_id, 41);
  const ProcessResult local = run_locally(agent("good.sh"), scratch_.path());
  EXPECT_EQ(result->run.termination, Termination::kExited);
  EXPECT_EQ(result->run.exit_code, local.exit_code);
  EXPECT_EQ(result->run.stdout_text, local.stdout_text);
}

// Issue 24 §3: a task of P jobs runs the keys on lines T*P+1 .. T*P+P one after
// another and commits each one's result on its own: a failing job stays its own.
TEST_F(SpoolTest, ATaskOfSeveralJobsCommitsEachJobsResultOnItsOwn) {
  std::vector<std::string> keys;
  for (char c : {'a', 'b', 'c', 'd', 'e'}) keys.push_back(std::string(64, c));
  const std::vector<std::string> agents = {"good.sh", "good.sh", "failing.sh", "good.sh",
                                           "crash.sh"};
  for (std::size_t i = 0; i < keys.size(); ++i)
    spool_.stage_job(keys[i], {{"protocol", 1}, {"job_id", keys[i]}}, agent(agents[i]));
  const std::string manifest = spool_.write_manifest("proofline-packed", keys);
  spool_.flush();
  EXPECT_EQ(run_array_task(spool_, manifest, 50, 1, 2).exit_status(), 0);  // lines 3, 4
  EXPECT_FALSE(spool_.read_result(keys[0]));
  EXPECT_FALSE(spool_.read_result(keys[1]));
  EXPECT_EQ(spool_.read_result(keys[2])->run.exit_code, 3);
  EXPECT_EQ(spool_.read_result(keys[3])->run.exit_code, 0);
  EXPECT_FALSE(spool_.read_result(keys[4]));
  EXPECT_EQ(run_array_task(spool_, manifest, 51, 2, 2).exit_status(), 0);  // line 5 only
  EXPECT_EQ(spool_.read_result(keys[4])->run.signal, SIGSEGV);
  EXPECT_EQ(spool_.read_result(keys[4])->slurm_job_id, 51);
  const ArraySubmission array{"proofline-packed", 50, 1, keys, 2};
  EXPECT_EQ(array.task_count(), 3u);
  EXPECT_EQ(array.task_of(3), 1);
}

TEST_F(SpoolTest, ArrayTaskBeyondTheManifestCommitsNothingAndSaysWhy) {
  const std::string manifest = spool_.write_manifest("proofline-short", {kKey});
  const ProcessResult script = run_array_task(spool_, manifest, 42, 1);
  EXPECT_EQ(script.exit_status(), 1);
  EXPECT_NE(script.stderr_tail.find(manifest + ": line 2: expected an inputs_key"),
            std::string::npos)
      << script.stderr_tail;
  EXPECT_TRUE(spool_.committed_keys().empty());
}

// The spool is the batch jobs' writing, not the user's input: a damaged file there
// is the environment's failure (exit 4).
TEST_F(SpoolTest, EditedCommittedResultIsAnEnvironmentErrorNamingTheFile) {
  run_batch(spool_, agent("good.sh"), 1);
  const std::string status_file = spool_.directory() + "/results/" + kKey + "/exit_status";
  write_file(status_file, "zero\n");
  try {
    spool_.read_result(kKey);
    FAIL() << "an exit status of 'zero' was accepted";
  } catch (const EnvironmentError& error) {
    EXPECT_NE(std::string(error.what()).find(status_file + ": expected an integer"),
              std::string::npos)
        << error.what();
  }
}

TEST(SpoolPathTest, RelativeSpoolPathIsMadeAbsolute) {
  ScratchDirectory scratch;
  const fs::path before = fs::current_path();
  fs::current_path(scratch.path());
  const Spool spool("relative-spool");
  fs::current_path(before);
  EXPECT_EQ(spool.directory(), (fs::path(scratch.path()) / "relative-spool").string());
  EXPECT_TRUE(fs::exists(spool.batch_script_path()));
}

// Issue 21: a result file that is a FIFO (whose open would block for ever) or that
// vanished is that job's damage, named, and reading it returns at once.
TEST_F(SpoolTest, AResultFileThatIsAFifoOrVanishedIsDamageNotAHang) {
  run_batch(spool_, agent("good.sh"), 5);
  const std::string dir = spool_.directory() + "/results/" + kKey;
  ASSERT_EQ(::unlink((dir + "/stdout").c_str()), 0);
  ASSERT_EQ(::mkfifo((dir + "/stdout").c_str(), 0600), 0);
  const auto begin = std::chrono::steady_clock::now();
  const std::optional<SpoolResult> fifo = spool_.read_result(kKey);
  EXPECT_LT(std::chrono::steady_clock::now() - begin, std::chrono::seconds(5));
  ASSERT_TRUE(fifo);
  EXPECT_EQ(fifo->damage, dir + "/stdout: expected a regular file, found a FIFO");
  ASSERT_EQ(::unlink((dir + "/stdout").c_str()), 0);
  const std::optional<SpoolResult> gone = spool_.take_result(kKey);
  ASSERT_TRUE(gone);
  EXPECT_NE(gone->damage.find("/stdout: cannot open: No such file or directory (it vanished"),
            std::string::npos)
      << gone->damage;
}

// With a launch file the batch script runs the agent through proofline-confine: the
// result is the local executor's, and records the confinement that ran; an agent
// whose bytes are not the planned ones does not run.
class ConfinedSpoolTest : public SpoolTest {
 protected:
  void SetUp() override {
    if (!sandbox::probe().usable()) GTEST_SKIP() << sandbox::probe().problem;
    write_file(scratch_.file("model.xml"), "<mujoco/>");
    document_ = {{"protocol", 1},
                 {"job_id", kKey},
                 {"model_path", scratch_.file("model.xml")},
                 {"model_sha256", sha256_hex(std::string("<mujoco/>"))}};
  }
  void stage(const std::string& agent_path, const std::string& sha256,
             const std::string& key = kKey) {
    nlohmann::json document = document_;
    document["job_id"] = key;
    spool_.stage_job(key, document, agent_path,
                     {std::string(test_paths::bin_dir()) + "/proofline-confine", "--sha256", sha256,
                      "--disk-limit", "1048576", "--protect", spool_.directory()});
  }
  nlohmann::json document_;
};

TEST_F(ConfinedSpoolTest, TheLauncherRunsTheAgentConfinedAndRecordsIt) {
  stage(agent("good.sh"), sha256_hex(read_file(agent("good.sh"))));
  ASSERT_EQ(run_batch(spool_, agent("good.sh"), 11).exit_status(), 0);
  const SpoolResult result = *spool_.read_result(kKey);
  EXPECT_EQ(result.damage, "");
  fs::create_directory(scratch_.file("local"));
  const ProcessResult local = run_locally(agent("good.sh"), scratch_.file("local"));
  EXPECT_EQ(result.run.exit_status(), 0) << result.run.stderr_tail;
  EXPECT_EQ(result.run.stdout_text, local.stdout_text);
  EXPECT_EQ(result.confinement.value("root", ""), "allowlist") << result.confinement.dump();
  EXPECT_EQ(result.confinement["limits"]["disk_bytes"], 1048576);
}

TEST_F(ConfinedSpoolTest, AnAgentThatIsNotThePlannedOneDoesNotRun) {
  stage(agent("good.sh"), sha256_hex(read_file(agent("weak.sh"))));
  run_batch(spool_, agent("good.sh"), 12);
  const SpoolResult result = *spool_.read_result(kKey);
  EXPECT_EQ(result.run.exit_code, 125);
  EXPECT_EQ(result.run.stdout_text, "");
  EXPECT_NE(result.run.stderr_tail.find("changed since planning"), std::string::npos)
      << result.run.stderr_tail;
}

// An array task of confined jobs runs them all in one launcher (proofline-confine
// --batch), each confined, judged and committed on its own: a crash or a time-out
// stays that job's, and the jobs after it still run.
TEST_F(ConfinedSpoolTest, AnArrayTaskRunsEachJobConfinedAndCommitsEachOnItsOwn) {
  const std::vector<std::pair<std::string, std::string>> jobs = {
      {std::string(63, 'a') + "1", "good.sh"},
      {std::string(63, 'a') + "2", "hang.sh"},
      {std::string(63, 'a') + "3", "crash.sh"},
      {std::string(63, 'a') + "4", "weak.sh"}};
  std::vector<std::string> keys;
  for (const auto& [key, name] : jobs) {
    stage(agent(name), sha256_hex(read_file(agent(name))), key);
    keys.push_back(key);
  }
  const std::string manifest = spool_.write_manifest("confined", keys);
  const auto begin = std::chrono::steady_clock::now();
  const ProcessResult task = run_array_task(spool_, manifest, 21, 0, 4, 1000);
  EXPECT_EQ(task.exit_status(), 0) << task.stderr_tail;
  // hang.sh alone takes its whole limit (1 s, then SIGTERM ends its sleep).
  EXPECT_LT(std::chrono::steady_clock::now() - begin, std::chrono::seconds(20));
  fs::create_directory(scratch_.file("local"));
  std::map<std::string, SpoolResult> results;
  for (const std::string& key : keys) {
    const std::optional<SpoolResult> result = spool_.read_result(key);
    ASSERT_TRUE(result) << key;
    EXPECT_EQ(result->damage, "");
    EXPECT_EQ(result->slurm_job_id, 21);
    EXPECT_EQ(result->confinement.value("root", ""), "allowlist") << result->confinement.dump();
    results.emplace(key, *result);
  }
  const ProcessResult good = run_locally(agent("good.sh"), scratch_.file("local"));
  const ProcessResult weak = run_locally(agent("weak.sh"), scratch_.file("local"));
  EXPECT_EQ(results[keys[0]].run.termination, Termination::kExited);
  EXPECT_EQ(results[keys[0]].run.stdout_text, good.stdout_text);
  EXPECT_EQ(results[keys[1]].run.termination, Termination::kTimedOut);
  EXPECT_EQ(results[keys[1]].run.signal, SIGTERM);
  EXPECT_NE(results[keys[1]].run.stderr_tail.find("waiting forever"), std::string::npos);
  EXPECT_EQ(results[keys[2]].run.termination, Termination::kSignaled);
  EXPECT_EQ(results[keys[2]].run.signal, SIGSEGV);
  EXPECT_EQ(results[keys[3]].run.termination, Termination::kExited);
  EXPECT_EQ(results[keys[3]].run.stdout_text, weak.stdout_text);
  // Nothing is left in the spool's staging names.
  for (const auto& entry : fs::directory_iterator(spool_.directory() + "/results"))
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
}

// A job of the batch whose agent is not the planned one gets its own refusal; the
// next job runs.
TEST_F(ConfinedSpoolTest, AnArrayTasksChangedAgentIsRefusedAloneAndTheNextJobRuns) {
  const std::string changed = std::string(63, 'b') + "1", fine = std::string(63, 'b') + "2";
  stage(agent("good.sh"), sha256_hex(read_file(agent("weak.sh"))), changed);
  stage(agent("good.sh"), sha256_hex(read_file(agent("good.sh"))), fine);
  const std::string manifest = spool_.write_manifest("refused", {changed, fine});
  ASSERT_EQ(run_array_task(spool_, manifest, 22, 0, 2).exit_status(), 0);
  const SpoolResult refused = *spool_.read_result(changed);
  EXPECT_EQ(refused.run.exit_code, 125);
  EXPECT_EQ(refused.run.stdout_text, "");
  EXPECT_NE(refused.run.stderr_tail.find("changed since planning"), std::string::npos)
      << refused.run.stderr_tail;
  EXPECT_EQ(spool_.read_result(fine)->run.exit_status(), 0)
      << spool_.read_result(fine)->run.stderr_tail;
}

}  // namespace
}  // namespace proofline::orchestrator
