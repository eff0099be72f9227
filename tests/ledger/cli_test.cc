// proofline verify / head / log, run as a user runs them: the program's exit
// status, and what it prints, for intact, tampered and unreadable ledgers.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "src/ledger/ledger.h"
#include "src/ledger/merkle.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

using testing::TempDir;

using testing::CommandResult;
using testing::slurp;

CommandResult proofline(const TempDir& dir, const std::string& args, const std::string& env = "") {
  return testing::run_proofline(dir, args, env);
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.file("proofline.db");
    auto ledger = testing::open_ledger(path_);
    ASSERT_TRUE(ledger);
    for (int i = 0; i < 6; ++i) {
      ASSERT_LEDGER_OK(ledger->append(testing::verdict(i % 2 ? "odd" : "even", i), nullptr));
    }
    TreeHead head;
    ASSERT_LEDGER_OK(ledger->publish_head(&head));
    ASSERT_LEDGER_OK(ledger->append(testing::verdict("even", 7), nullptr));
  }

  // The root recomputed from the stored fields without the ledger's verify.
  std::string independent_root_hex() {
    auto ledger = testing::open_reader(path_);
    std::vector<Hash> leaves;
    EXPECT_TRUE(ledger
                    ->for_each([&](const Entry& entry) {
                      leaves.push_back(testing::independent_leaf_hash(
                          entry.seq, to_string(entry.kind), entry.claim_id, entry.time,
                          entry.payload, entry.claims_map));
                      return true;
                    })
                    .ok());
    return to_hex(merkle::root(leaves));
  }

  TempDir dir_{/*prefer_memory=*/true};
  std::string path_;
};

TEST_F(CliTest, VerifyOfAnIntactLedgerExitsZero) {
  const CommandResult run = proofline(dir_, "verify");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("intact: 8 entries"), std::string::npos) << run.out;
}

TEST_F(CliTest, HeadPrintsSizeAndRootThatVerifyAccepts) {
  const CommandResult head = proofline(dir_, "head");
  ASSERT_EQ(head.status, 0) << head.err;
  EXPECT_EQ(head.out, "8:" + independent_root_hex() + "\n");
  const CommandResult run =
      proofline(dir_, "verify --head " + head.out.substr(0, head.out.size() - 1));
  EXPECT_EQ(run.status, 0) << run.err;
}

TEST_F(CliTest, VerifyOfATamperedLedgerExitsOneNamingTheEntry) {
  ASSERT_EQ(testing::raw_sql(path_, std::string(testing::kDropTriggers) +
                                        "UPDATE entries SET claim_id = 'odd' WHERE seq = 2"),
            "");
  const CommandResult run = proofline(dir_, "verify");
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("proofline.db: entry 2: leaf hash does not match"), std::string::npos)
      << run.err;
}

TEST_F(CliTest, VerifyAgainstAHeadTheLedgerNoLongerExtendsExitsOne) {
  const std::string other_root(64, 'a');
  const CommandResult run = proofline(dir_, "verify --head 3:" + other_root);
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("the given head 3:" + other_root), std::string::npos) << run.err;
}

TEST_F(CliTest, VerifyOfAMissingLedgerExitsTwo) {
  const CommandResult run = proofline(dir_, "verify --ledger absent.db");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("absent.db: no ledger here"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.file("absent.db")));
}

TEST_F(CliTest, VerifyOfAFileThatIsNotALedgerExitsTwo) {
  { std::ofstream(dir_.file("notes.txt")) << "hello\n"; }
  const CommandResult run = proofline(dir_, "verify --ledger notes.txt");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("notes.txt: not a proofline ledger"), std::string::npos) << run.err;
}

TEST_F(CliTest, VerifyOfANewerSchemaExitsTwoInOneLine) {
  const std::string newer = std::to_string(Ledger::kSchemaVersion + 1);
  ASSERT_EQ(testing::raw_sql(
                path_, "UPDATE meta SET value = '" + newer + "' WHERE key = 'schema_version'"),
            "");
  const CommandResult run = proofline(dir_, "verify --ledger proofline.db");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("proofline.db: ledger schema version " + newer +
                         " is newer than this build reads (" +
                         std::to_string(Ledger::kSchemaVersion) + ")"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

TEST_F(CliTest, MalformedHeadOptionExitsTwo) {
  const CommandResult run = proofline(dir_, "verify --head 12:xyz");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--head: expected SIZE:ROOT"), std::string::npos) << run.err;
}

TEST_F(CliTest, LedgerPathComesFromTheEnvironment) {
  std::filesystem::rename(path_, dir_.file("elsewhere.db"));
  const CommandResult run = proofline(dir_, "head", "PROOFLINE_LEDGER=elsewhere.db");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out.rfind("8:", 0), 0u) << run.out;
}

TEST_F(CliTest, LogJsonIsAnArrayOfEntriesWithSeqKindClaimIdTimeAndPayload) {
  const CommandResult run = proofline(dir_, "log --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json log = nlohmann::json::parse(run.out);
  ASSERT_TRUE(log.is_array());
  ASSERT_EQ(log.size(), 8u);
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(log[i]["seq"], i);
    EXPECT_TRUE(log[i]["time"].is_string());
    EXPECT_TRUE(log[i]["claim_id"].is_string());
    EXPECT_TRUE(log[i]["payload"].is_object());
  }
  EXPECT_EQ(log[1]["kind"], "verdict");
  EXPECT_EQ(log[1]["claim_id"], "odd");
  EXPECT_EQ(log[1]["payload"]["marker"], "m100001");
  EXPECT_EQ(log[6]["kind"], "tree_head");
}

TEST_F(CliTest, LogOfOneClaimListsOnlyItsEntries) {
  const CommandResult run = proofline(dir_, "log --json --claim odd");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json log = nlohmann::json::parse(run.out);
  ASSERT_EQ(log.size(), 3u);
  for (const auto& entry : log) EXPECT_EQ(entry["claim_id"], "odd");
}

TEST_F(CliTest, HeadPublishStoresAHeadThatVerifyThenChecks) {
  const CommandResult publish = proofline(dir_, "head --publish");
  ASSERT_EQ(publish.status, 0) << publish.err;
  auto ledger = testing::open_reader(path_);
  std::vector<TreeHead> heads;
  ASSERT_LEDGER_OK(ledger->stored_heads(&heads));
  ASSERT_EQ(heads.size(), 2u);
  EXPECT_EQ(publish.out, std::to_string(heads[1].size) + ":" + to_hex(heads[1].root) + "\n");
  const CommandResult run = proofline(dir_, "verify");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("4 recorded heads checked"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace proofline::ledger
