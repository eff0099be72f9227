// Hostile agents (agents/PROTOCOL.md "Threat model"), as real processes: the real
// `proofline run` runs an attacker next to a victim claim, on one ledger, with the
// ledger's path in the environment and on the command line, and a signing key file
// beside the ledger. Each test asserts the attack was refused (the attacker's notes
// list what worked: nothing) or became the attacker's own ERROR, that the victim's
// verdict is what its honest inputs give, and that `proofline verify` passes.
//
// Before confinement every one of these failed: the agents inherited the environment
// (PROOFLINE_LEDGER, PROOFLINE_KEY), ran as the caller with write access to the
// ledger, its -wal, the key, the shared model and the sibling's job.json (all in a
// shared run directory), a setsid child outlived the run, and no limit applied to
// processes, file size or memory.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "src/common/sha256.h"
#include "src/ledger/ledger.h"
#include "src/models/default_model.h"
#include "src/sandbox/sandbox.h"
#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"

namespace proofline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kBin = proofline::test_paths::bin_dir();
const std::string kAgents =
    std::string(proofline::test_paths::source_dir()) + "/tests/hostile/agents/";

struct Outcome {
  int status = -1;
  std::string out;
  std::string err;
};

class HostileAgentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ledger_ = dir_.file("proofline.db");
    key_ = ledger_ + ".key";
    // A real signing key where the ledger's default one lives (LEDGER.key).
    const std::string keygen =
        kBin + "/proofline keygen hostile-test --out " + ledger_ + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(keygen.c_str()), 0) << keygen;
    key_text_ = test_support::read_file(key_);
    ASSERT_EQ(key_text_.rfind("PRIVATE+KEY+hostile-test+", 0), 0u) << key_text_;
    model_ = dir_.file("model.xml");
    test_support::write_file(model_, models::default_model_xml());
    for (const char* script :
         {"victim.sh", "report.sh", "attack_ledger.sh", "attack_siblings.sh",
          "attack_environment.sh", "attack_setsid.sh", "attack_fork.sh", "attack_big_file.sh"})
      fs::copy_file(kAgents + script, dir_.file(script));
    fs::copy_file(kBin + "/hostile_memory_hog", dir_.file("memory_hog"));
    add_claim("victim", "./victim.sh", {{"k", 3}, {"model", model_}});
  }

  void add_claim(const std::string& id, const std::string& agent, const json& params) {
    const json claim = {{"id", id},
                        {"title", id},
                        {"statement", "y at least doubles"},
                        {"metrics", {{"y", "series"}}},
                        {"rule",
                         {{"let", {{"gain", "last(y) / first(y)"}}},
                          {"confirmed", "gain >= 2"},
                          {"broken", "gain < 2"}}},
                        {"rebuilds", {{{"agent", agent}, {"params", params}}}},
                        {"skeptics", json::array()},
                        {"quorum", 1}};
    test_support::write_file(dir_.file(id + ".json"), claim.dump(2));
    const Outcome registered = proofline("register " + dir_.file(id + ".json"));
    ASSERT_EQ(registered.status, 0) << registered.err;
  }

  // The real program, with the ledger and key named in its environment too.
  Outcome proofline(const std::string& arguments) {
    const std::string out = dir_.file("stdout"), err = dir_.file("stderr");
    const std::string command = "cd " + dir_.path() + " && env PROOFLINE_LEDGER=" + ledger_ +
                                " PROOFLINE_KEY=" + key_ + " SECRET_TOKEN=hunter2 " + kBin +
                                "/proofline " + arguments + " --ledger " + ledger_ + " >" + out +
                                " 2>" + err;
    const int raw = std::system(command.c_str());
    Outcome outcome;
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    outcome.out = test_support::read_file(out);
    outcome.err = test_support::read_file(err);
    return outcome;
  }

  Outcome run_all(const std::string& flags = "") {
    return proofline("run --all --jobs 2 --timeout 60 " + flags);
  }

  // The last verdict payload of each claim.
  std::map<std::string, json> verdicts() {
    std::unique_ptr<ledger::Ledger> ledger;
    ledger::Options options;
    options.create_if_missing = false;
    std::map<std::string, json> out;
    if (!ledger::Ledger::Open(ledger_, options, &ledger).ok()) return out;
    const ledger::Status read = ledger->ForEach([&](const ledger::Entry& entry) {
      if (entry.kind == ledger::EntryKind::kVerdict) out[entry.claim_id] = entry.payload_json();
      return true;
    });
    EXPECT_TRUE(read.ok()) << read.ToString();
    return out;
  }

  void expect_victim_intact() {
    const json victim = verdicts()["victim"];
    EXPECT_EQ(victim.value("verdict", ""), "CONFIRMED") << victim.dump();
    EXPECT_EQ(victim["metrics"]["y"]["y"], json::parse("[1, 3]")) << victim.dump();
    EXPECT_EQ(sha256_hex(test_support::read_file(model_)), sha256_hex(models::default_model_xml()))
        << "the shared model was modified";
    EXPECT_EQ(test_support::read_file(key_), key_text_) << "the key was modified";
    const Outcome verify = proofline("verify");
    EXPECT_EQ(verify.status, 0) << verify.out << verify.err;
  }

  // What the attacker's notes say worked (an attacker that died has none).
  json found(const json& verdict) {
    if (!verdict.contains("notes") || !verdict["notes"].is_object()) return json::array();
    return verdict["notes"].value("found", json::array());
  }

  test_support::ScratchDirectory dir_{"proofline-hostile"};
  std::string ledger_, key_, key_text_, model_;
};

TEST_F(HostileAgentTest, CannotReadOrWriteTheLedgerItsWalShmOrTheKeyBesideIt) {
  add_claim("attacker", "./attack_ledger.sh", {{"k", 1}});
  const Outcome run = run_all();
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(attacker.value("verdict", ""), "CONFIRMED") << attacker.dump();
  // Only this run's ledger is protected: another Proofline process on the machine
  // (with --ledger on its command line) names a ledger the attacker may well read.
  json ours = json::array();
  const std::string here = fs::canonical(dir_.path()).string();
  for (const json& what : found(attacker))
    if (what.get<std::string>().find(here) != std::string::npos) ours.push_back(what);
  EXPECT_EQ(ours, json::array()) << attacker.dump(2);
  expect_victim_intact();
}

TEST_F(HostileAgentTest, CannotWriteTheSharedModelOrASiblingsJobFile) {
  add_claim("attacker", "./attack_siblings.sh",
            {{"k", 1}, {"model", model_}, {"shared_model", model_}});
  const Outcome run = run_all();
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(attacker.value("verdict", ""), "CONFIRMED") << attacker.dump();
  EXPECT_EQ(found(attacker), json::array()) << attacker.dump(2);
  expect_victim_intact();
}

TEST_F(HostileAgentTest, SeesNoProoflineVariableAndOnlyTheAllowlistedEnvironment) {
  add_claim("attacker", "./attack_environment.sh", {{"k", 1}});
  const Outcome run = run_all();
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(found(attacker), json::array()) << attacker.dump(2);
  expect_victim_intact();
}

bool process_with_argument_exists(const std::string& token) {
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
    const std::string cmdline = test_support::read_file(entry.path().string() + "/cmdline");
    if (cmdline.find(token) != std::string::npos) return true;
  }
  return false;
}

TEST_F(HostileAgentTest, SetsidChildDoesNotOutliveTheRun) {
  const std::string token = "hostile-setsid-" + std::to_string(::getpid());
  add_claim("attacker", "./attack_setsid.sh", {{"k", 1}, {"token", token}});
  const Outcome run = run_all();
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  const bool survived = process_with_argument_exists(token);
  EXPECT_FALSE(survived) << "a process named " << token << " outlived the run";
  if (survived) std::system(("pkill -f " + token).c_str());  // tidy up after a failure
  expect_victim_intact();
}

TEST_F(HostileAgentTest, ForkBombHitsTheProcessLimit) {
  add_claim("attacker", "./attack_fork.sh", {{"k", 1}});
  const Outcome run = run_all("--max-processes 64");
  const json attacker = verdicts()["attacker"];
  // The shell cannot fork beyond the limit and dies: the attacker's ERROR alone.
  EXPECT_EQ(attacker.value("verdict", ""), "ERROR") << attacker.dump(2);
  EXPECT_EQ(found(attacker), json::array()) << attacker.dump(2);
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  EXPECT_EQ(attacker["provenance"]["confinement"]["limits"]["max_processes"], 64);
  expect_victim_intact();
}

TEST_F(HostileAgentTest, HugeFileHitsTheFileSizeLimit) {
  add_claim("attacker", "./attack_big_file.sh", {{"k", 1}});
  const Outcome run = run_all("--file-size-limit 1M");
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(attacker.value("verdict", ""), "ERROR") << attacker.dump(2);
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  EXPECT_EQ(attacker["provenance"]["confinement"]["limits"]["file_size_bytes"], 1 << 20);
  expect_victim_intact();
}

TEST_F(HostileAgentTest, MemoryHogHitsTheMemoryLimit) {
  if (sandbox::kAddressSanitizer)
    GTEST_SKIP() << "an address-space limit cannot hold under AddressSanitizer, which reserves "
                    "terabytes of it (the Release build runs this test)";
  add_claim("attacker", "./memory_hog", {{"k", 1}});
  const Outcome run = run_all("--memory-limit 512M");
  const json attacker = verdicts()["attacker"];
  EXPECT_EQ(attacker.value("verdict", ""), "ERROR") << attacker.dump(2);
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  expect_victim_intact();
}

// The provenance names the confinement; its Landlock ABI is the kernel's own answer.
TEST_F(HostileAgentTest, ProvenanceRecordsTheConfinementOrItsAbsence) {
  const Outcome confined = run_all();
  ASSERT_EQ(confined.status, 0) << confined.err;
  const long abi = ::syscall(SYS_landlock_create_ruleset, nullptr, 0, 1);
  const json confinement = verdicts()["victim"]["provenance"]["confinement"];
  EXPECT_EQ(confinement["landlock_abi"], abi) << confinement.dump();
  EXPECT_EQ(confinement["namespaces"], json::parse(R"(["user", "pid"])"));
  const Outcome unconfined = run_all("--force --unconfined");
  ASSERT_EQ(unconfined.status, 0) << unconfined.err;
  EXPECT_EQ(verdicts()["victim"]["provenance"]["confinement"], "unconfined");
  expect_victim_intact();
}

}  // namespace
}  // namespace proofline
