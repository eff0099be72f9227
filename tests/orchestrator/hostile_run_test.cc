// Bad input never costs other work (agents/PROTOCOL.md §5), and concurrent runs
// never run or record one job twice, tested with the real proofline program and
// real agent scripts on one ledger file.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "src/common/json_file.h"
#include "src/ledger/ledger.h"
#include "tests/support/build_paths.h"
#include "tests/support/proofline_process.h"

namespace proofline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test_support::run_concurrently;
using test_support::run_proofline;
using test_support::ScratchDirectory;

std::string agent_source(const std::string& name) {
  return std::string(proofline::test_paths::source_dir()) + "/tests/orchestrator/agents/" + name;
}

// A toy claim `id` in `scratch` whose rebuilds are these scripts (copied beside it).
std::string write_claim(const ScratchDirectory& scratch, const std::string& id,
                        const std::vector<std::string>& agents) {
  json claim = read_json_file(std::string(proofline::test_paths::source_dir()) +
                              "/tests/e2e/toy-growth/toy-growth.json");
  claim["id"] = id;
  claim["rebuilds"] = json::array();
  for (const std::string& agent : agents) {
    if (!fs::exists(scratch.file(agent))) fs::copy_file(agent_source(agent), scratch.file(agent));
    claim["rebuilds"].push_back(
        {{"agent", "./" + agent}, {"params", {{"k", claim["rebuilds"].size()}}}});
  }
  const std::string path = scratch.file(id + ".json");
  std::ofstream(path) << claim.dump(2);
  return path;
}

std::vector<json> verdicts(const std::string& path) {
  std::unique_ptr<ledger::Ledger> ledger;
  ledger::Options options;
  options.read_only = true;
  std::vector<json> out;
  EXPECT_TRUE(ledger::Ledger::open(path, options, &ledger).ok());
  if (!ledger) return out;
  const ledger::Status read = ledger->for_each([&](const ledger::Entry& entry) {
    if (entry.kind == ledger::EntryKind::kVerdict) out.push_back(entry.payload_json());
    return true;
  });
  EXPECT_TRUE(read.ok()) << read.to_string();
  return out;
}

TEST(HostileRunTest, EachHostileOutputIsAnErrorOfItsOwnAndTheGoodClaimIsRecorded) {
  ScratchDirectory scratch;
  const std::string ledger = scratch.file("ledger.db");
  const std::map<std::string, std::string> expected_reasons = {
      {"hostile-overflow.sh", "within the range of a double"},
      {"hostile-deep.sh", "expected at most 64 levels"},
      {"hostile-utf8-name.sh", "UTF-8"},
      {"hostile-duplicate.sh", "\"y\" again"},
      {"hostile-nan.sh", "use null for an undefined number"},
      {"hostile-log-line.sh", "stdout must hold only the result document; write logs to stderr"}};
  std::vector<std::string> hostile;
  for (const auto& [agent, reason] : expected_reasons) hostile.push_back(agent);
  for (const std::string& file :
       {write_claim(scratch, "good", {"good.sh"}), write_claim(scratch, "hostile", hostile)}) {
    const auto outcome = run_proofline({"register", file, "--ledger", ledger}, scratch);
    ASSERT_EQ(outcome.status, 0) << outcome.err;
  }

  const auto run = run_proofline({"run", "--all", "--ledger", ledger}, scratch);
  EXPECT_EQ(run.status, 1) << run.out << run.err;  // a completed run with ERRORs
  std::map<std::string, json> by_agent;
  for (const json& verdict : verdicts(ledger)) by_agent[verdict["agent"]] = verdict;
  ASSERT_EQ(by_agent.size(), expected_reasons.size() + 1) << run.out << run.err;
  EXPECT_EQ(by_agent["./good.sh"]["verdict"], "CONFIRMED");
  for (const auto& [agent, reason] : expected_reasons) {
    const json& verdict = by_agent["./" + agent];
    EXPECT_EQ(verdict["verdict"], "ERROR") << agent;
    EXPECT_NE(verdict["reason"].get<std::string>().find(reason), std::string::npos)
        << agent << ": " << verdict["reason"];
  }
  // The ledger the run wrote is intact.
  EXPECT_EQ(run_proofline({"verify", "--ledger", ledger}, scratch).status, 0);
}

TEST(HostileRunTest, AgentGoneSinceRegistrationIsRefusedOrWhenAllowedAnErrorForItsJobAlone) {
  ScratchDirectory scratch;
  const std::string ledger = scratch.file("ledger.db");
  ASSERT_EQ(
      run_proofline({"register", write_claim(scratch, "good", {"good.sh"}), "--ledger", ledger},
                    scratch)
          .status,
      0);
  // Its own copy of the script, so that removing it leaves good.sh in place.
  fs::copy_file(agent_source("good.sh"), scratch.file("vanishing.sh"));
  ::chmod(scratch.file("vanishing.sh").c_str(), 0755);
  json claim = read_json_file(write_claim(scratch, "vanished", {}));
  claim["rebuilds"] = json::array({{{"agent", "./vanishing.sh"}}});
  std::ofstream(scratch.file("vanished.json")) << claim.dump();
  ASSERT_EQ(run_proofline({"register", scratch.file("vanished.json"), "--ledger", ledger}, scratch)
                .status,
            0);
  fs::remove(scratch.file("vanishing.sh"));

  // A missing agent is a stale one (src/claims/agent_identity.h): refused, nothing run.
  const auto refused = run_proofline({"run", "--all", "--ledger", ledger}, scratch);
  EXPECT_EQ(refused.status, 2) << refused.out << refused.err;
  EXPECT_TRUE(verdicts(ledger).empty());
  const auto run =
      run_proofline({"run", "--all", "--allow-stale-agents", "--ledger", ledger}, scratch);
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  std::map<std::string, json> by_claim;
  for (const json& verdict : verdicts(ledger)) by_claim[verdict["agent"]] = verdict;
  ASSERT_EQ(by_claim.size(), 2u) << run.out << run.err;
  EXPECT_EQ(by_claim["./good.sh"]["verdict"], "CONFIRMED");
  EXPECT_EQ(by_claim["./vanishing.sh"]["verdict"], "ERROR");
  EXPECT_NE(by_claim["./vanishing.sh"]["reason"].get<std::string>().find("no such file"),
            std::string::npos)
      << by_claim["./vanishing.sh"];
}

TEST(ConcurrentRunTest, FourRunsOnOneLedgerRunAndRecordEachJobOnce) {
  ScratchDirectory scratch;
  const std::string ledger = scratch.file("ledger.db");
  const std::string counter = scratch.file("executions");
  // An agent that counts its executions in a file, then measures as good.sh does.
  {
    std::ofstream script(scratch.file("counting.sh"));
    script << "#!/bin/sh\necho \"$2\" >> '" << counter << "'\nsleep 0.2\n"
           << "echo '{\"protocol\": 1, \"agent\": {\"name\": \"counting\", \"version\": \"1\"}, "
              "\"metrics\": {\"y\": {\"x_name\": \"alpha\", \"x\": [1, 2], \"y\": [1.0, 2.5]}}}'\n";
  }
  ::chmod(scratch.file("counting.sh").c_str(), 0755);
  constexpr int kClaims = 6, kRebuilds = 3, kRuns = 4;
  for (int c = 0; c < kClaims; ++c) {
    const std::string id = "counted-" + std::to_string(c);
    const std::string file =
        write_claim(scratch, id, std::vector<std::string>(kRebuilds, "counting.sh"));
    ASSERT_EQ(run_proofline({"register", file, "--ledger", ledger}, scratch).status, 0);
  }
  // Unconfined: the counter file lies outside every job's directory, which a confined
  // agent cannot write (tests/hostile shows that); what is tested here is the lease.
  const std::vector<std::string> run = {"run",          "--all",    "--jobs", "2",
                                        "--unconfined", "--ledger", ledger};
  for (const auto& outcome :
       run_concurrently(std::vector<std::vector<std::string>>(kRuns, run), scratch)) {
    EXPECT_EQ(outcome.status, 0) << outcome.out << outcome.err;
  }
  const std::vector<json> recorded = verdicts(ledger);
  std::set<std::string> keys;
  for (const json& verdict : recorded) {
    EXPECT_EQ(verdict["verdict"], "CONFIRMED") << verdict["reason"];
    EXPECT_TRUE(keys.insert(verdict["inputs_key"].get<std::string>()).second)
        << "recorded twice: " << verdict["inputs_key"];
  }
  EXPECT_EQ(recorded.size(), static_cast<std::size_t>(kClaims * kRebuilds));
  // Every job ran exactly once, counted by the agents themselves.
  std::ifstream executions(counter);
  std::string line;
  int count = 0;
  while (std::getline(executions, line)) ++count;
  EXPECT_EQ(count, kClaims * kRebuilds);
}

}  // namespace
}  // namespace proofline
