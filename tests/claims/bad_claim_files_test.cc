// `proofline register` (and `amend`) refuse a claim file that could not run or could
// not be read safely: one line naming the file and what was expected, exit status
// 2, and nothing appended to the ledger. Each case here was accepted before.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "src/common/json_file.h"
#include "src/ledger/ledger.h"
#include "tests/support/build_paths.h"
#include "tests/support/proofline_process.h"

namespace proofline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test_support::run_proofline;
using test_support::ScratchDirectory;

class BadClaimFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string source =
        std::string(proofline::test_paths::source_dir()) + "/tests/e2e/toy-growth/";
    fs::copy_file(source + "toy-agent.sh", scratch_.file("toy-agent.sh"));
    claim_ = read_json_file(source + "toy-growth.json");
    ledger_ = scratch_.file("ledger.db");
    // A ledger holding one good claim: a refused register must leave it as it is.
    std::ofstream(scratch_.file("good.json")) << claim_.dump();
    const auto outcome =
        run_proofline({"register", scratch_.file("good.json"), "--ledger", ledger_}, scratch_);
    ASSERT_EQ(outcome.status, 0) << outcome.err;
  }

  std::uint64_t ledger_size() {
    std::unique_ptr<ledger::Ledger> ledger;
    ledger::Options options;
    options.read_only = true;
    EXPECT_TRUE(ledger::Ledger::open(ledger_, options, &ledger).ok());
    std::uint64_t size = 0;
    if (ledger) {
      EXPECT_TRUE(ledger->size(&size).ok());
    }
    return size;
  }

  // Registers `file` and expects a one-line refusal containing `expected`.
  void expect_refused(const std::string& file, const std::string& expected) {
    const auto outcome = run_proofline({"register", file, "--ledger", ledger_}, scratch_);
    EXPECT_EQ(outcome.status, 2) << outcome.out << outcome.err;
    EXPECT_NE(outcome.err.find(expected), std::string::npos) << outcome.err;
    EXPECT_NE(outcome.err.find(file), std::string::npos) << outcome.err;
    EXPECT_EQ(std::count(outcome.err.begin(), outcome.err.end(), '\n'), 1) << outcome.err;
    EXPECT_EQ(ledger_size(), 1u) << "something was appended for " << file;
  }

  std::string write(const std::string& name, const json& document) {
    std::ofstream(scratch_.file(name)) << document.dump();
    return scratch_.file(name);
  }

  // The claim with another id (so that it is new) and `agent` as its one rebuild.
  json with_agent(const std::string& id, const std::string& agent) {
    json claim = claim_;
    claim["id"] = id;
    claim["rebuilds"][0]["agent"] = agent;
    return claim;
  }

  ScratchDirectory scratch_;
  json claim_;
  std::string ledger_;
};

TEST_F(BadClaimFilesTest, MissingAgentIsRefused) {
  expect_refused(write("a.json", with_agent("missing-agent", "./nowhere.sh")), "no such file");
}

TEST_F(BadClaimFilesTest, NonExecutableAgentIsRefused) {
  std::ofstream(scratch_.file("plain.sh")) << "#!/bin/sh\n";
  ::chmod(scratch_.file("plain.sh").c_str(), 0644);
  expect_refused(write("a.json", with_agent("plain-agent", "./plain.sh")), "not executable");
}

TEST_F(BadClaimFilesTest, DirectoryAgentIsRefused) {
  fs::create_directory(scratch_.file("agentdir"));
  expect_refused(write("a.json", with_agent("dir-agent", "./agentdir")), "not a regular file");
}

TEST_F(BadClaimFilesTest, MissingModelIsRefused) {
  json claim = with_agent("missing-model", "./toy-agent.sh");
  claim["rebuilds"][0]["params"]["model"] = "no-such-model.xml";
  expect_refused(write("a.json", claim), "expected a model file");
}

TEST_F(BadClaimFilesTest, OverlongIdIsRefused) {
  json claim = claim_;
  claim["id"] = std::string(65, 'a');
  expect_refused(write("a.json", claim), "at most 64 characters");
}

TEST_F(BadClaimFilesTest, DuplicateKeyIsRefused) {
  // Two "confirmed" branches: a reader sees one, the program would freeze the other.
  const std::string path = scratch_.file("dup.json");
  std::string text = claim_.dump();
  text.replace(text.find("\"confirmed\":"), 0, "\"confirmed\":\"gain >= 0\",");
  std::ofstream(path) << text;
  expect_refused(path, "\"confirmed\" again");
}

TEST_F(BadClaimFilesTest, FileAboveOneMebibyteIsRefused) {
  json claim = claim_;
  claim["statement"] = std::string((1 << 20) + 1, 'x');
  expect_refused(write("big.json", claim), "expected at most 1048576 bytes");
}

TEST_F(BadClaimFilesTest, DeepNestingIsRefusedWithoutCrashing) {
  // 20 000 levels of study nesting crashed `register` with SIGSEGV.
  std::string study;
  for (int i = 0; i < 20000; ++i) study += "{\"a\":";
  study += "1";
  for (int i = 0; i < 20000; ++i) study += "}";
  std::string text = claim_.dump();
  text.insert(text.size() - 1, ",\"study\":" + study);
  const std::string path = scratch_.file("deep.json");
  std::ofstream(path) << text;
  expect_refused(path, "expected at most 64 levels");
}

TEST_F(BadClaimFilesTest, DeviceIsRefusedAsNotARegularFile) {
  expect_refused("/dev/zero", "expected a regular file, found a character device");
}

TEST_F(BadClaimFilesTest, FifoIsRefusedWithoutBlocking) {
  const std::string fifo = scratch_.file("claim.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_refused(fifo, "expected a regular file, found a FIFO");
}

TEST_F(BadClaimFilesTest, RuleThatNamesNoMetricIsRefused) {
  json claim = claim_;
  claim["id"] = "no-metric";
  claim["rule"]["confirmed"] = "1 > 0";
  expect_refused(write("a.json", claim), "names at least one metric");
}

TEST_F(BadClaimFilesTest, AmendRefusesAMissingAgentAndAppendsNothing) {
  json claim = with_agent("toy-growth", "./gone.sh");
  const std::string path = write("amend.json", claim);
  const auto outcome =
      run_proofline({"amend", path, "--reason", "new agent", "--ledger", ledger_}, scratch_);
  EXPECT_EQ(outcome.status, 2) << outcome.err;
  EXPECT_NE(outcome.err.find("no such file"), std::string::npos) << outcome.err;
  EXPECT_EQ(ledger_size(), 1u);
}

}  // namespace
}  // namespace proofline
