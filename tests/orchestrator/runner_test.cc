#include "src/orchestrator/runner.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "src/build_info/build_info.h"
#include "src/claims/claim.h"
#include "src/common/sha256.h"
#include "src/orchestrator/run_plan.h"
#include "tests/orchestrator/test_support.h"
#include "tests/support/build_paths.h"
#include "tests/support/toy_claim.h"

namespace proofline::orchestrator {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;
using testing::process_alive;
using testing::read_file;
using testing::ScratchDirectory;

std::string agents_directory() {
  return std::string(proofline::test_paths::source_dir()) + "/tests/orchestrator/agents";
}

// The docs/design.md §4 toy claim with the given rebuild and skeptic scripts.
claims::Claim toy_claim(const std::vector<std::string>& rebuilds,
                        const std::vector<std::string>& skeptics = {}) {
  json document = test_support::toy_claim_document();
  for (const std::string& agent : rebuilds)
    document["rebuilds"].push_back({{"agent", "./" + agent}, {"params", {{"k", 2}}}});
  for (const std::string& agent : skeptics)
    document["skeptics"].push_back({{"agent", "./" + agent}, {"refutes_if", "gain < 1.5"}});
  return claims::claim_from_document(document, agents_directory() + "/toy-growth.json",
                                     agents_directory());
}

std::unique_ptr<ledger::Ledger> open_ledger(const std::string& path) {
  std::unique_ptr<ledger::Ledger> ledger;
  const ledger::Status status = ledger::Ledger::open(path, ledger::Options(), &ledger);
  EXPECT_TRUE(status.ok()) << status.message();
  return ledger;
}

// Every verdict payload in the ledger, in order.
std::vector<json> verdicts_in(ledger::Ledger& ledger) {
  std::vector<json> out;
  const ledger::Status status = ledger.for_each([&](const ledger::Entry& entry) {
    if (entry.kind == ledger::EntryKind::kVerdict) out.push_back(entry.payload_json());
    return true;
  });
  EXPECT_TRUE(status.ok()) << status.message();
  return out;
}

struct Run {
  RunSummary summary;
  std::vector<json> verdicts;
};

RunOptions fast_options(const std::string& run_directory) {
  RunOptions options;
  options.jobs = 4;
  options.timeout = 1s;
  options.kill_grace = 200ms;
  options.stdout_limit = 64 * 1024;
  options.run_directory = run_directory;
  options.keep_run_directory = true;
  return options;
}

RunSummary run_claim(const claims::Claim& claim, ledger::Ledger& ledger, RunOptions options) {
  claims::PlanOptions plan = plan_options_for_run(options.run_directory);
  plan.use_default_agent_directories = false;
  std::vector<ClaimJobs> work{{claim, claims::plan_jobs(claim, 1, plan)}};
  return run_jobs(work, ledger, options);
}

// ---------------------------------------------------------------------------
// One run of a claim whose roster holds every kind of fault; each test looks at
// one job's verdict as the ledger recorded it.

const std::vector<std::string> kFaultRoster = {"good.sh",   "crash.sh",   "hang.sh",
                                               "silent.sh", "garbage.sh", "huge.sh",
                                               "nan.sh",    "nonzero.sh", "weak.sh"};

class FaultRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new ScratchDirectory();
    fs::create_directory(scratch_->file("run"));
    auto ledger = open_ledger(scratch_->file("ledger.db"));
    summary_ = run_claim(toy_claim(kFaultRoster, {"skeptic.sh"}), *ledger,
                         fast_options(scratch_->file("run")));
    verdicts_ = new std::map<std::string, json>();
    for (const json& verdict : verdicts_in(*ledger)) {
      const std::string label = verdict.at("role").get<std::string>() + "[" +
                                std::to_string(verdict.at("roster_index").get<int>()) + "]";
      (*verdicts_)[label] = verdict;
      ++counts_[label];
    }
  }
  static void TearDownTestSuite() {
    delete verdicts_;
    delete scratch_;
  }

  static const json& rebuild(const std::string& agent) {
    for (std::size_t i = 0; i < kFaultRoster.size(); ++i)
      if (kFaultRoster[i] == agent) return verdicts_->at("rebuild[" + std::to_string(i) + "]");
    throw std::logic_error("no agent " + agent);
  }
  static std::string reason(const std::string& agent) {
    return rebuild(agent).at("reason").get<std::string>();
  }

  static ScratchDirectory* scratch_;
  static RunSummary summary_;
  static std::map<std::string, json>* verdicts_;
  static std::map<std::string, int> counts_;
};
ScratchDirectory* FaultRunTest::scratch_ = nullptr;
RunSummary FaultRunTest::summary_;
std::map<std::string, json>* FaultRunTest::verdicts_ = nullptr;
std::map<std::string, int> FaultRunTest::counts_;

TEST_F(FaultRunTest, EveryJobIsRecordedExactlyOnce) {
  EXPECT_EQ(summary_.planned, kFaultRoster.size() + 1);
  EXPECT_EQ(summary_.recorded, kFaultRoster.size() + 1);
  EXPECT_FALSE(summary_.interrupted);
  ASSERT_EQ(counts_.size(), kFaultRoster.size() + 1);
  for (const auto& [label, count] : counts_) EXPECT_EQ(count, 1) << label;
}

TEST_F(FaultRunTest, WellBehavedAgentIsConfirmed) {
  EXPECT_EQ(rebuild("good.sh").at("verdict"), "CONFIRMED") << reason("good.sh");
  EXPECT_DOUBLE_EQ(rebuild("good.sh").at("lets").at("gain").get<double>(), 2.5);
}

TEST_F(FaultRunTest, WeakGainIsBroken) {
  EXPECT_EQ(rebuild("weak.sh").at("verdict"), "BROKEN") << reason("weak.sh");
}

TEST_F(FaultRunTest, CrashIsAnErrorNamingTheSignal) {
  EXPECT_EQ(rebuild("crash.sh").at("verdict"), "ERROR");
  EXPECT_EQ(reason("crash.sh").rfind("killed by signal SIGSEGV", 0), 0u) << reason("crash.sh");
  EXPECT_EQ(rebuild("crash.sh").at("provenance").at("stderr_tail"), "about to crash\n");
  EXPECT_EQ(rebuild("crash.sh").at("provenance").at("exit_status"), 128 + SIGSEGV);
}

TEST_F(FaultRunTest, HangTimesOutAndItsChildIsGone) {
  EXPECT_EQ(rebuild("hang.sh").at("verdict"), "ERROR");
  EXPECT_EQ(reason("hang.sh"), "timed out after 1s; stderr: hanging");
  // The child is named by its work directory, RUN/job/work in the agent's view
  // (stderr "hanging" shows the script got past starting it); nothing of the job
  // is on the host's disk.
  const std::string name = "hang-child:" + scratch_->file("run") + "/job/work";
  for (const auto& process : fs::directory_iterator("/proc"))
    EXPECT_EQ(read_file(process.path().string() + "/cmdline").find(name), std::string::npos)
        << "the hung agent's child survived: " << process.path();
  for (const auto& entry : fs::directory_iterator(scratch_->file("run")))
    if (entry.is_directory()) {
      EXPECT_EQ(entry.path().filename(), "view") << "a job left " << entry.path();
      EXPECT_TRUE(fs::is_empty(entry.path())) << entry.path();
    }
}

TEST_F(FaultRunTest, EmptyOutputIsAnError) {
  EXPECT_EQ(rebuild("silent.sh").at("verdict"), "ERROR");
  EXPECT_EQ(reason("silent.sh"), "agent stdout: empty (expected one JSON result document)");
}

TEST_F(FaultRunTest, GarbageIsAnErrorWithLineAndColumn) {
  EXPECT_EQ(rebuild("garbage.sh").at("verdict"), "ERROR");
  EXPECT_EQ(reason("garbage.sh").rfind("agent stdout:1:", 0), 0u) << reason("garbage.sh");
}

TEST_F(FaultRunTest, HugeDocumentIsAnError) {
  EXPECT_EQ(rebuild("huge.sh").at("verdict"), "ERROR");
  EXPECT_EQ(reason("huge.sh"), "result document exceeds 65536 bytes");
}

TEST_F(FaultRunTest, NullNumberIsInconclusive) {
  EXPECT_EQ(rebuild("nan.sh").at("verdict"), "INCONCLUSIVE") << reason("nan.sh");
  EXPECT_TRUE(rebuild("nan.sh").at("metrics").at("y").at("y")[1].is_null());
}

TEST_F(FaultRunTest, NonZeroExitIsAnErrorDespiteAValidDocument) {
  EXPECT_EQ(rebuild("nonzero.sh").at("verdict"), "ERROR");
  EXPECT_EQ(reason("nonzero.sh"), "exited with status 3; stderr: could not converge");
}

TEST_F(FaultRunTest, SkepticVariantsChecksAndRefutesIfAreRecorded) {
  const json& skeptic = verdicts_->at("skeptic[0]");
  ASSERT_EQ(skeptic.at("variants").size(), 2u);
  EXPECT_EQ(skeptic.at("variants")[0].at("label"), "steep");
  EXPECT_EQ(skeptic.at("variants")[0].at("verdict"), "CONFIRMED");  // 3.0 / 1.0 >= 2
  EXPECT_EQ(skeptic.at("variants")[0].at("refutes_if"), false);
  EXPECT_EQ(skeptic.at("variants")[1].at("verdict"), "BROKEN");  // 1.2 / 1.0 < 2
  EXPECT_EQ(skeptic.at("variants")[1].at("refutes_if"), true);   // 1.2 < 1.5
  ASSERT_EQ(skeptic.at("checks").size(), 1u);
  EXPECT_EQ(skeptic.at("checks")[0].at("passed"), false);
  EXPECT_EQ(skeptic.at("notes").at("comment"), "skeptical");
  EXPECT_EQ(skeptic.at("provenance").at("agent_version"), "2");
}

TEST_F(FaultRunTest, ProvenanceNamesAgentModelHostAndTimes) {
  const json& good = rebuild("good.sh");
  const json& provenance = good.at("provenance");
  EXPECT_EQ(provenance.at("agent_path"), agents_directory() + "/good.sh");
  EXPECT_EQ(provenance.at("agent_sha256"), sha256_file_hex(agents_directory() + "/good.sh"));
  // The toy claim has no study and no model: no robot is copied into its jobs.
  EXPECT_EQ(provenance.at("model_sha256"), "");
  EXPECT_EQ(provenance.at("model_path"), "");
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  EXPECT_EQ(provenance.at("host"), host);
  EXPECT_LE(provenance.at("start_time").get<std::string>(),
            provenance.at("end_time").get<std::string>());
  EXPECT_EQ(provenance.at("exit_status"), 0);
  EXPECT_EQ(provenance.at("stderr_tail"), "good agent measured\n");
  EXPECT_EQ(provenance.at("project_commit"), proofline::project_commit());
  EXPECT_EQ(good.at("params"), json({{"k", 2}}));
}

// The stamp names the commit of the source tree that was built: git's own answer,
// read here independently of the build.
TEST(ProjectCommitTest, NamesTheSourceTreesHeadCommit) {
  const std::string command = "git -C '" + std::string(proofline::test_paths::source_dir()) +
                              "' rev-parse HEAD 2>/dev/null";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char line[128] = {0};
  const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
  const int status = ::pclose(pipe);
  if (!read || status != 0) GTEST_SKIP() << "the source tree is not a git checkout";
  const std::string head = std::string(line).substr(0, 40);
  const std::string& stamped = proofline::project_commit();
  EXPECT_EQ(stamped.substr(0, 40), head);
  EXPECT_TRUE(stamped.size() == 40 || stamped.substr(40) == "-dirty") << stamped;
}

// ---------------------------------------------------------------------------

TEST(RunnerTest, RerunSkipsJobsAlreadyRecorded) {
  ScratchDirectory scratch;
  auto ledger = open_ledger(scratch.file("ledger.db"));
  const claims::Claim claim = toy_claim({"good.sh", "weak.sh"});
  run_claim(claim, *ledger, fast_options(scratch.path()));
  const RunSummary second = run_claim(claim, *ledger, fast_options(scratch.path()));
  EXPECT_EQ(second.skipped, 2u);
  EXPECT_EQ(second.recorded, 0u);
  EXPECT_EQ(verdicts_in(*ledger).size(), 2u);
}

TEST(RunnerTest, ErroredJobIsRetriedOnRerun) {
  ScratchDirectory scratch;
  auto ledger = open_ledger(scratch.file("ledger.db"));
  const claims::Claim claim = toy_claim({"good.sh", "crash.sh"});
  run_claim(claim, *ledger, fast_options(scratch.path()));
  const RunSummary second = run_claim(claim, *ledger, fast_options(scratch.path()));
  EXPECT_EQ(second.skipped, 1u);
  EXPECT_EQ(second.recorded, 1u);
  EXPECT_EQ(second.errors, 1u);
  EXPECT_EQ(verdicts_in(*ledger).size(), 3u);
}

TEST(RunnerTest, ForceRunsRecordedJobsAgain) {
  ScratchDirectory scratch;
  auto ledger = open_ledger(scratch.file("ledger.db"));
  const claims::Claim claim = toy_claim({"good.sh"});
  run_claim(claim, *ledger, fast_options(scratch.path()));
  RunOptions options = fast_options(scratch.path());
  options.force = true;
  const RunSummary second = run_claim(claim, *ledger, options);
  EXPECT_EQ(second.skipped, 0u);
  EXPECT_EQ(second.recorded, 1u);
  EXPECT_EQ(verdicts_in(*ledger).size(), 2u);
}

TEST(RunnerTest, OneWorkerAndFourWorkersGiveTheSameVerdicts) {
  const claims::Claim claim = toy_claim(
      {"good.sh", "weak.sh", "nan.sh", "crash.sh", "garbage.sh", "good.sh"}, {"skeptic.sh"});
  // What must not depend on scheduling: everything but times and the workdir.
  auto essence = [](ledger::Ledger& ledger) {
    std::map<std::string, json> out;
    for (json verdict : verdicts_in(ledger)) {
      verdict.erase("provenance");
      out[verdict.at("inputs_key").get<std::string>()] = verdict;
    }
    return out;
  };
  std::map<std::string, json> by_workers[2];
  for (int i = 0; i < 2; ++i) {
    ScratchDirectory scratch;
    auto ledger = open_ledger(scratch.file("ledger.db"));
    RunOptions options = fast_options(scratch.path());
    options.jobs = i == 0 ? 1 : 4;
    run_claim(claim, *ledger, options);
    by_workers[i] = essence(*ledger);
  }
  EXPECT_EQ(by_workers[0].size(), 7u);
  EXPECT_EQ(by_workers[0], by_workers[1]);
}

// From its eighth confined job on, a run binds /etc from a directory it wrote once
// (local_executor.h); the jobs before it see the /etc made in their own tmpfs. Every
// job sees the same /etc, and none can write to it; the directory is gone after the run.
TEST(RunnerTest, EveryJobOfALongRunSeesTheSameReadOnlyEtc) {
  ScratchDirectory scratch;
  auto ledger = open_ledger(scratch.file("ledger.db"));
  RunOptions options = fast_options(scratch.path());
  options.jobs = 2;
  options.timeout = 20s;
  const RunSummary summary =
      run_claim(toy_claim(std::vector<std::string>(12, "etc-digest.sh")), *ledger, options);
  ASSERT_EQ(summary.recorded, 12u);
  std::set<double> digests;
  for (const json& verdict : verdicts_in(*ledger)) {
    ASSERT_EQ(verdict.at("verdict"), "BROKEN") << verdict.dump();  // gain = y[2] / y[0] = 0
    const json& y = verdict.at("metrics").at("y").at("y");
    ASSERT_EQ(y.size(), 3u) << verdict.dump();
    digests.insert(y[1].get<double>());
    EXPECT_EQ(y[2], 0) << "a job wrote to /etc";
  }
  EXPECT_EQ(digests.size(), 1u) << "jobs saw different /etc";
  for (const auto& entry : fs::directory_iterator(scratch.path()))
    EXPECT_NE(entry.path().filename().string().rfind("etc.", 0), 0u) << entry.path();
}

TEST(RunnerTest, RunDirectoryIsRemovedUnlessKept) {
  ScratchDirectory scratch;
  auto ledger = open_ledger(scratch.file("ledger.db"));
  fs::create_directory(scratch.file("run"));
  RunOptions options = fast_options(scratch.file("run"));
  options.keep_run_directory = false;
  run_claim(toy_claim({"good.sh"}), *ledger, options);
  EXPECT_FALSE(fs::exists(scratch.file("run")));
}

// An agent's error names the paths it was handed; they are gone once the job ends, so
// the recorded reason names the model by the file it was copied from and the job
// directory's files by their names in it, confined and not.
TEST(RunnerTest, AnErrorsReasonNamesNoPathOfTheVanishedJobDirectory) {
  for (const bool confine : {true, false}) {
    SCOPED_TRACE(confine ? "confined" : "unconfined");
    ScratchDirectory scratch;
    auto ledger = open_ledger(scratch.file("ledger.db"));
    fs::create_directory(scratch.file("run"));
    const std::string model = scratch.file("arm.xml");
    std::FILE* file = std::fopen(model.c_str(), "w");
    ASSERT_NE(file, nullptr);
    std::fputs("<mujoco/>\n", file);
    std::fclose(file);
    json document = test_support::toy_claim_document();
    document["rebuilds"].push_back(
        {{"agent", "./model-unreadable.sh"}, {"params", {{"k", 2}, {"model", model}}}});
    const claims::Claim claim = claims::claim_from_document(
        document, agents_directory() + "/toy-growth.json", agents_directory());
    RunOptions options = fast_options(scratch.file("run"));
    options.confine = confine;
    run_claim(claim, *ledger, options);
    const std::vector<json> verdicts = verdicts_in(*ledger);
    ASSERT_EQ(verdicts.size(), 1u);
    const std::string reason = verdicts[0].at("reason").get<std::string>();
    EXPECT_EQ(reason,
              "exited with status 1; stderr: cannot parse " + model + " (job job.json, cwd work)");
    EXPECT_EQ(reason.find(scratch.file("run")), std::string::npos) << reason;
  }
}

}  // namespace
}  // namespace proofline::orchestrator
