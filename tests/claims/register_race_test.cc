// One writer, no races: concurrent `proofline register` and `proofline amend` of one
// claim id, as real processes on one ledger file. The schema decides (one version 1
// per id, versions consecutive), so exactly one register wins and the losers are
// refused as a changed file is; amendments get versions 2..N+1 without duplicates.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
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

constexpr int kWriters = 8;

// The toy claim with the threshold `threshold`: a different rule per threshold.
std::string write_claim(const ScratchDirectory& scratch, const std::string& name, int threshold) {
  const std::string source =
      std::string(proofline::test_paths::source_dir()) + "/tests/e2e/toy-growth/";
  if (!fs::exists(scratch.file("toy-agent.sh"))) {
    fs::copy_file(source + "toy-agent.sh", scratch.file("toy-agent.sh"));
  }
  json claim = read_json_file(source + "toy-growth.json");
  claim["rule"]["confirmed"] = "gain >= " + std::to_string(threshold);
  claim["rule"]["broken"] = "gain < " + std::to_string(threshold);
  const std::string path = scratch.file(name);
  std::ofstream(path) << claim.dump(2);
  return path;
}

// (kind, version) of every claim entry of the ledger.
std::vector<std::pair<ledger::EntryKind, int>> claim_entries(const std::string& path) {
  std::unique_ptr<ledger::Ledger> ledger;
  ledger::Options options;
  options.read_only = true;
  std::vector<std::pair<ledger::EntryKind, int>> entries;
  EXPECT_TRUE(ledger::Ledger::open(path, options, &ledger).ok());
  if (!ledger) return entries;
  const ledger::Status read = ledger->for_each([&](const ledger::Entry& entry) {
    if (entry.kind == ledger::EntryKind::kClaimRegistered ||
        entry.kind == ledger::EntryKind::kClaimAmended)
      entries.emplace_back(entry.kind, entry.payload_json().at("version").get<int>());
    return true;
  });
  EXPECT_TRUE(read.ok()) << read.to_string();
  return entries;
}

TEST(RegisterRaceTest, ConcurrentRegistersOfOneIdGiveExactlyOneVersionOne) {
  for (int round = 0; round < 4; ++round) {
    ScratchDirectory scratch;
    const std::string ledger = scratch.file("ledger.db");
    std::vector<std::vector<std::string>> commands;
    for (int i = 0; i < kWriters; ++i) {
      commands.push_back({"register",
                          write_claim(scratch, "claim" + std::to_string(i) + ".json", 2 + i),
                          "--ledger", ledger});
    }
    const auto outcomes = run_concurrently(commands, scratch);
    int registered = 0;
    for (const auto& outcome : outcomes) {
      if (outcome.status == 0) {
        EXPECT_NE(outcome.out.find("registered, version 1"), std::string::npos) << outcome.out;
        ++registered;
      } else {
        EXPECT_EQ(outcome.status, 2) << outcome.err;
        EXPECT_NE(outcome.err.find("is registered (version 1"), std::string::npos) << outcome.err;
        EXPECT_NE(outcome.err.find("proofline amend"), std::string::npos) << outcome.err;
        // One line of error; the first writer of a new ledger may also announce the
        // signing key it created, which is a notice, not part of the refusal.
        std::string error = outcome.err;
        if (error.rfind("proofline: new signing key", 0) == 0) error.erase(0, error.find('\n') + 1);
        EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << outcome.err;
      }
    }
    EXPECT_EQ(registered, 1) << "round " << round;
    const auto entries = claim_entries(ledger);
    ASSERT_EQ(entries.size(), 1u) << "round " << round;
    EXPECT_EQ(entries[0].second, 1);
  }
}

TEST(RegisterRaceTest, ConcurrentAmendsGetConsecutiveVersionsWithoutDuplicates) {
  ScratchDirectory scratch;
  const std::string ledger = scratch.file("ledger.db");
  ASSERT_EQ(
      run_proofline({"register", write_claim(scratch, "base.json", 2), "--ledger", ledger}, scratch)
          .status,
      0);
  std::vector<std::vector<std::string>> commands;
  for (int i = 0; i < kWriters; ++i) {
    commands.push_back({"amend", write_claim(scratch, "amend" + std::to_string(i) + ".json", 3 + i),
                        "--reason", "threshold " + std::to_string(3 + i), "--ledger", ledger});
  }
  for (const auto& outcome : run_concurrently(commands, scratch)) {
    EXPECT_EQ(outcome.status, 0) << outcome.err;
    EXPECT_NE(outcome.out.find("amended, version"), std::string::npos) << outcome.out;
  }
  std::vector<int> versions;
  for (const auto& [kind, version] : claim_entries(ledger)) versions.push_back(version);
  std::vector<int> expected;
  for (int v = 1; v <= kWriters + 1; ++v) expected.push_back(v);
  EXPECT_EQ(versions, expected);  // in ledger order: 1, 2, ..., N+1, no duplicate, no gap
}

}  // namespace
}  // namespace proofline
