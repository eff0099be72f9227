// `proofline register` and `proofline run` driven from the outside, as a user would:
// the programs are spawned here with posix_spawn, the agents are shell scripts, and
// the verdicts are read back from the ledger file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "src/common/canonical_json.h"
#include "src/common/json_file.h"
#include "src/common/sha256.h"
#include "src/ledger/ledger.h"
#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"
#include "tests/support/spawn.h"

namespace proofline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

using Scratch = test_support::ScratchDirectory;
using test_support::read_file;

// A running program whose stdout and stderr go to files.
struct Program {
  pid_t pid = -1;
  std::string out_file;
  std::string err_file;
};

Program spawn(const std::vector<std::string>& args, const Scratch& scratch,
              const std::vector<std::string>& extra_env = {}) {
  static int serial = 0;
  Program program;
  program.out_file = scratch.file("out." + std::to_string(++serial));
  program.err_file = scratch.file("err." + std::to_string(serial));
  const std::string binary = std::string(proofline::test_paths::bin_dir()) + "/proofline";
  const std::vector<std::string> environment =
      test_support::environment_without({"PROOFLINE_LEDGER"}, extra_env);
  program.pid = test_support::spawn_program(binary, args, {"", program.out_file, program.err_file},
                                            &environment);
  EXPECT_GE(program.pid, 0);
  return program;
}

struct Finished {
  int status = -1;  // exit code
  std::string out;
  std::string err;
};

Finished wait_for(const Program& program) {
  Finished finished;
  finished.status = test_support::exit_code(test_support::wait_for_status(program.pid));
  finished.out = read_file(program.out_file);
  finished.err = read_file(program.err_file);
  return finished;
}

Finished proofline(const std::vector<std::string>& args, const Scratch& scratch,
                   const std::vector<std::string>& extra_env = {}) {
  return wait_for(spawn(args, scratch, extra_env));
}

std::vector<json> verdicts(const std::string& ledger_path) {
  std::unique_ptr<ledger::Ledger> ledger;
  ledger::Options options;
  options.create_if_missing = false;
  std::vector<json> out;
  if (!ledger::Ledger::open(ledger_path, options, &ledger).ok()) return out;
  const ledger::Status read = ledger->for_each([&](const ledger::Entry& entry) {
    if (entry.kind == ledger::EntryKind::kVerdict) out.push_back(entry.payload_json());
    return true;
  });
  EXPECT_TRUE(read.ok()) << read.to_string();
  return out;
}

bool alive(pid_t pid) {
  if (::kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

void copy_agent(const std::string& from, const std::string& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  fs::permissions(to, fs::perms::owner_all, fs::perm_options::add);
}

std::string source(const std::string& relative) {
  return std::string(proofline::test_paths::source_dir()) + "/" + relative;
}

// A claim file in `scratch` with the toy rule and these rebuild scripts from
// tests/orchestrator/agents, copied beside it.
std::string write_claim(const Scratch& scratch, const std::string& id,
                        const std::vector<std::string>& rebuilds) {
  json claim = read_json_file(source("tests/e2e/toy-growth/toy-growth.json"));
  claim["id"] = id;
  claim["rebuilds"] = json::array();
  for (const std::string& agent : rebuilds) {
    copy_agent(source("tests/orchestrator/agents/" + agent), scratch.file(agent));
    claim["rebuilds"].push_back(
        {{"agent", "./" + agent}, {"params", {{"k", claim["rebuilds"].size()}}}});
  }
  const std::string path = scratch.file(id + ".json");
  std::ofstream(path) << claim.dump(2);
  return path;
}

TEST(RunEndToEndTest, ToyClaimIsRegisteredRunAndConfirmedInTheLedger) {
  Scratch scratch;
  fs::create_directory(scratch.file("toy"));
  fs::copy_file(source("tests/e2e/toy-growth/toy-growth.json"),
                scratch.file("toy/toy-growth.json"));
  copy_agent(source("tests/e2e/toy-growth/toy-agent.sh"), scratch.file("toy/toy-agent.sh"));
  const std::string ledger = scratch.file("ledger.db");

  const Finished registered =
      proofline({"register", scratch.file("toy/toy-growth.json"), "--ledger", ledger}, scratch);
  ASSERT_EQ(registered.status, 0) << registered.err;
  const Finished run = proofline({"run", "toy-growth", "--ledger", ledger}, scratch);
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("toy-growth v1 rebuilds[0] (./toy-agent.sh): CONFIRMED"),
            std::string::npos)
      << run.out;
  EXPECT_EQ(run.err, "");  // quiet when not a terminal

  const std::vector<json> recorded = verdicts(ledger);
  ASSERT_EQ(recorded.size(), 1u);
  const json& verdict = recorded[0];
  EXPECT_EQ(verdict.at("verdict"), "CONFIRMED");
  EXPECT_DOUBLE_EQ(verdict.at("lets").at("gain").get<double>(), 2.5 / 1.0);
  EXPECT_EQ(verdict.at("claim_hash"),
            sha256_hex(canonical_json(read_json_file(scratch.file("toy/toy-growth.json")))));
  EXPECT_EQ(verdict.at("provenance").at("agent_sha256"),
            sha256_file_hex(scratch.file("toy/toy-agent.sh")));
  EXPECT_EQ(verdict.at("provenance").at("stderr_tail"), "toy: measuring y over alpha\n");
}

TEST(RunEndToEndTest, RerunSkipsRecordedJobsAndSaysSo) {
  Scratch scratch;
  const std::string ledger = scratch.file("ledger.db");
  ASSERT_EQ(proofline({"register", write_claim(scratch, "twice", {"good.sh"}), "--ledger", ledger},
                      scratch)
                .status,
            0);
  ASSERT_EQ(proofline({"run", "--all", "--ledger", ledger}, scratch).status, 0);
  const Finished second = proofline({"run", "twice", "--ledger", ledger}, scratch);
  EXPECT_EQ(second.status, 0) << second.err;
  EXPECT_NE(second.out.find("skipped, CONFIRMED already recorded"), std::string::npos)
      << second.out;
  EXPECT_EQ(verdicts(ledger).size(), 1u);
}

TEST(RunEndToEndTest, ErroredJobMakesTheRunExitOneAndIsRecorded) {
  Scratch scratch;
  const std::string ledger = scratch.file("ledger.db");
  ASSERT_EQ(proofline({"register", write_claim(scratch, "faulty", {"good.sh", "crash.sh"}),
                       "--ledger", ledger},
                      scratch)
                .status,
            0);
  const Finished run = proofline({"run", "faulty", "--ledger", ledger, "--timeout", "5"}, scratch);
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  const std::vector<json> recorded = verdicts(ledger);
  ASSERT_EQ(recorded.size(), 2u);
  int errors = 0;
  for (const json& verdict : recorded) errors += verdict.at("verdict") == "ERROR";
  EXPECT_EQ(errors, 1);
}

TEST(RunEndToEndTest, UnknownClaimIsBadInput) {
  Scratch scratch;
  const std::string ledger = scratch.file("ledger.db");
  ASSERT_EQ(proofline({"register", write_claim(scratch, "known", {"good.sh"}), "--ledger", ledger},
                      scratch)
                .status,
            0);
  const Finished run = proofline({"run", "unknown", "--ledger", ledger}, scratch);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("found \"unknown\" (registered: known)"), std::string::npos) << run.err;
}

TEST(RunEndToEndTest, SigintKillsAgentsKeepsFinishedVerdictsAndARerunCompletesTheRest) {
  Scratch scratch;
  const std::string ledger = scratch.file("ledger.db");
  std::ofstream(scratch.file("slow.hold")) << "hold\n";
  ASSERT_EQ(
      proofline({"register",
                 write_claim(scratch, "interrupted", {"good.sh", "good.sh", "slow.sh", "slow.sh"}),
                 "--ledger", ledger},
                scratch)
          .status,
      0);
  const Program running =
      spawn({"run", "interrupted", "--ledger", ledger, "--jobs", "4"}, scratch, {});
  // The slow agents' processes, by their command line (pids inside their own PID
  // namespaces would name nothing here).
  const std::string slow_script = scratch.file("slow.sh");
  auto running_slow_agents = [&] {
    std::vector<pid_t> found;
    for (const auto& entry : fs::directory_iterator("/proc")) {
      const std::string name = entry.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      if (read_file(entry.path().string() + "/cmdline").find(slow_script) != std::string::npos)
        found.push_back(std::stoi(name));
    }
    return found;
  };

  // Wait until both fast jobs are recorded and both slow agents are running.
  std::vector<pid_t> slow;
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < give_up) {
    slow = running_slow_agents();
    if (slow.size() == 2 && verdicts(ledger).size() == 2) break;
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(slow.size(), 2u);
  ASSERT_EQ(verdicts(ledger).size(), 2u);

  const auto sent = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(running.pid, SIGINT), 0);
  const Finished interrupted = wait_for(running);
  EXPECT_LT(std::chrono::steady_clock::now() - sent, 5s);
  EXPECT_EQ(interrupted.status, 128 + SIGINT) << interrupted.err;
  EXPECT_NE(interrupted.err.find("interrupted by SIGINT"), std::string::npos) << interrupted.err;
  for (pid_t pid : slow) EXPECT_FALSE(alive(pid)) << "slow agent " << pid << " survived Ctrl-C";
  EXPECT_EQ(verdicts(ledger).size(), 2u);  // the killed jobs are not recorded

  fs::remove(scratch.file("slow.hold"));
  const Finished rerun = proofline({"run", "interrupted", "--ledger", ledger}, scratch);
  EXPECT_EQ(rerun.status, 0) << rerun.err;
  const std::vector<json> recorded = verdicts(ledger);
  ASSERT_EQ(recorded.size(), 4u);
  std::set<int> roster;
  for (const json& verdict : recorded) {
    EXPECT_EQ(verdict.at("verdict"), "CONFIRMED");
    roster.insert(verdict.at("roster_index").get<int>());
  }
  EXPECT_EQ(roster, (std::set<int>{0, 1, 2, 3}));
}

}  // namespace
}  // namespace proofline
