// The proofline program's register, amend, show and status commands on a real ledger file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>

#include "src/claims/claim.h"
#include "src/claims/plan.h"
#include "src/claims/verdict_key.h"
#include "src/claims/verdict_record.h"
#include "src/common/json_file.h"
#include "src/common/sha256.h"
#include "src/ledger/ledger.h"
#include "src/ledger/signing.h"
#include "src/models/default_model.h"
#include "tests/claims/temp_directory.h"
#include "tests/support/build_paths.h"

namespace proofline {
namespace {

using nlohmann::json;

struct Outcome {
  int status = -1;
  std::string out;
  std::string err;
};

class ClaimCommandsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string claims = std::string(proofline::test_paths::source_dir()) + "/claims/";
    claim_ = directory_.write("toy-growth.json", read_text_file(claims + "toy-growth.json"));
    directory_.write("toy-agent.sh", read_text_file(claims + "toy-agent.sh"), true);
    ledger_ = directory_.file("ledger.db");
  }

  Outcome run(const std::string& arguments) {
    const std::string out = directory_.file("stdout"), err = directory_.file("stderr");
    const std::string command = std::string(proofline::test_paths::bin_dir()) + "/proofline " +
                                arguments + " --ledger " + ledger_ + " >" + out + " 2>" + err;
    const int raw = std::system(command.c_str());
    Outcome outcome;
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    outcome.out = read_text_file(out);
    outcome.err = read_text_file(err);
    return outcome;
  }

  std::uint64_t ledger_size() {
    std::unique_ptr<ledger::Ledger> ledger;
    EXPECT_TRUE(ledger::Ledger::open(ledger_, {}, &ledger).ok());
    std::uint64_t size = 0;
    EXPECT_TRUE(ledger->size(&size).ok());
    return size;
  }

  void edit_claim(const std::function<void(json&)>& edit) {
    json document = read_json_file(claim_);
    edit(document);
    directory_.write("toy-growth.json", document.dump(2));
  }

  // A verdict entry as the runner would append it for the claim's job now; a second
  // decisive verdict of the job is a forced rerun and names the entry it repeats.
  void append_verdict(const std::string& verdict,
                      std::optional<std::uint64_t> rerun_of = std::nullopt) {
    const claims::Claim claim = claims::load_claim_file(claim_);
    claims::PlanOptions options;
    options.default_model_sha256 = sha256_hex(models::default_model_xml());
    options.use_default_agent_directories = false;
    const claims::Job job = claims::plan_jobs(claim, 1, options)[0];
    claims::VerdictRecord record;
    record.claim_hash = claim.hash;
    record.claim_version = 1;
    record.role = claims::Role::kRebuild;
    record.roster_index = 0;
    record.agent = "./toy-agent.sh";
    record.params = job.params;
    record.inputs_key = job.inputs_key;
    record.verdict = claims::parse_verdict(verdict);
    record.reason = verdict == "CONFIRMED" ? "confirmed holds" : "broken holds";
    record.provenance.agent_sha256 = job.agent_sha256;
    record.provenance.model_sha256 = job.model_sha256;
    record.rerun_of = rerun_of;
    std::unique_ptr<ledger::Ledger> ledger;
    ASSERT_TRUE(
        ledger::open_signed(ledger_, ledger::key_path_for(ledger_, "", ""), {}, &ledger, nullptr)
            .ok());
    std::uint64_t seq = 0;
    ASSERT_TRUE(ledger->append(claims::verdict_entry("toy-growth", record), &seq).ok());
  }

  testing::TempDirectory directory_;
  std::string claim_;
  std::string ledger_;
};

TEST_F(ClaimCommandsTest, RegisterThenRegisterAgainSaysUnchanged) {
  const Outcome first = run("register " + claim_);
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_EQ(first.out.rfind("toy-growth: registered, version 1, sha256 ", 0), 0u) << first.out;
  const Outcome second = run("register " + claim_);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(second.out.rfind("toy-growth: unchanged, version 1, sha256 ", 0), 0u) << second.out;
  EXPECT_EQ(ledger_size(), 1u);
}

TEST_F(ClaimCommandsTest, RegisterJsonReportsTheHashOfTheClaim) {
  const Outcome outcome = run("register --json " + claim_);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const json out = json::parse(outcome.out);
  EXPECT_EQ(out["claims"][0]["outcome"], "registered");
  EXPECT_EQ(out["claims"][0]["hash"], claims::load_claim_file(claim_).hash);
  EXPECT_EQ(out["claims"][0]["seq"], 0);
}

TEST_F(ClaimCommandsTest, ChangedClaimIsRefusedWithStatusTwoAndTheLedgerUntouched) {
  ASSERT_EQ(run("register " + claim_).status, 0);
  edit_claim([](json& d) { d["rule"]["confirmed"] = "gain >= 3"; });
  const Outcome refused = run("register " + claim_);
  EXPECT_EQ(refused.status, 2);
  EXPECT_EQ(refused.out, "");
  EXPECT_EQ(refused.err.rfind("proofline: " + claim_ + ": claim \"toy-growth\" is registered", 0),
            0u)
      << refused.err;
  EXPECT_NE(refused.err.find("proofline amend " + claim_ + " --reason TEXT"), std::string::npos);
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1);
  EXPECT_EQ(ledger_size(), 1u);
}

TEST_F(ClaimCommandsTest, MalformedClaimIsRefusedBeforeTheLedgerIsCreated) {
  edit_claim([](json& d) { d["quorum"] = 5; });
  const Outcome refused = run("register " + claim_);
  EXPECT_EQ(refused.status, 2);
  EXPECT_EQ(refused.err, "proofline: " + claim_ +
                             ": $.quorum: expected an integer from 1 to 1 (the number of "
                             "rebuilds), found 5\n");
  EXPECT_FALSE(std::filesystem::exists(ledger_));
}

TEST_F(ClaimCommandsTest, AmendKeepsTheOldVersionVisibleInShow) {
  ASSERT_EQ(run("register " + claim_).status, 0);
  edit_claim([](json& d) {
    d["rule"]["confirmed"] = "gain >= 3";
    d["rule"]["broken"] = "gain < 3";
  });
  const Outcome amended = run("amend " + claim_ + " --reason 'stricter threshold'");
  ASSERT_EQ(amended.status, 0) << amended.err;
  EXPECT_EQ(amended.out.rfind("toy-growth: amended, version 2, sha256 ", 0), 0u) << amended.out;

  const Outcome shown = run("show toy-growth --json");
  ASSERT_EQ(shown.status, 0) << shown.err;
  const json show = json::parse(shown.out);
  EXPECT_EQ(show["version"], 2);
  EXPECT_EQ(show["rule"]["confirmed"], "gain >= 3");
  ASSERT_EQ(show["versions"].size(), 2u);
  EXPECT_EQ(show["versions"][0]["rule"]["confirmed"], "gain >= 2");
  EXPECT_EQ(show["versions"][1]["reason"], "stricter threshold");
  EXPECT_EQ(show["versions"][1]["previous_hash"], show["versions"][0]["hash"]);
  EXPECT_EQ(show["hash"], claims::load_claim_file(claim_).hash);
}

TEST_F(ClaimCommandsTest, AmendWithoutAReasonIsAUsageError) {
  ASSERT_EQ(run("register " + claim_).status, 0);
  EXPECT_EQ(run("amend " + claim_).status, 2);
  EXPECT_EQ(ledger_size(), 1u);
}

TEST_F(ClaimCommandsTest, ShowOfAnUnknownClaimIsBadInput) {
  ASSERT_EQ(run("register " + claim_).status, 0);
  const Outcome outcome = run("show no-such-claim");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.err.find("\"no-such-claim\""), std::string::npos) << outcome.err;
}

TEST_F(ClaimCommandsTest, ShowPrintsTheRuleExactlyAsRegistered) {
  ASSERT_EQ(run("register " + claim_).status, 0);
  const Outcome outcome = run("show toy-growth");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const json rule = read_json_file(claim_)["rule"];
  EXPECT_NE(outcome.out.find("  rule: " + rule.dump() + "\n"), std::string::npos) << outcome.out;
}

TEST_F(ClaimCommandsTest, StatusWithoutVerdictsIsIncompleteAndStale) {
  ASSERT_EQ(run("register " + claim_).status, 0);
  const Outcome outcome = run("status --json");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const json claim = json::parse(outcome.out)["claims"][0];
  EXPECT_EQ(claim["id"], "toy-growth");
  EXPECT_EQ(claim["status"], "INCOMPLETE");
  EXPECT_EQ(claim["version"], 1);
  EXPECT_EQ(claim["rebuilds"], json({{"verdict", nullptr}, {"agree", 0}, {"total", 1}}));
  EXPECT_EQ(claim["skeptics"], json({{"refuted", 0}, {"total", 0}}));
  EXPECT_EQ(claim["stale"], true);
  EXPECT_EQ(claim["stale_reasons"],
            json({"rebuilds[0] (./toy-agent.sh) has no verdict for version 1"}));
}

TEST_F(ClaimCommandsTest, StatusWithAConfirmingVerdictIsConfirmedAndFresh) {
  ASSERT_EQ(run("register " + claim_).status, 0);
  append_verdict("CONFIRMED");
  const Outcome outcome = run("status --json");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const json claim = json::parse(outcome.out)["claims"][0];
  EXPECT_EQ(claim["status"], "CONFIRMED");
  EXPECT_EQ(claim["rebuilds"], json({{"verdict", "CONFIRMED"}, {"agree", 1}, {"total", 1}}));
  EXPECT_EQ(claim["stale"], false) << claim.dump();
  EXPECT_EQ(claim["stale_reasons"], json::array());
}

TEST_F(ClaimCommandsTest, StatusSaysStaleWhenTheAgentBinaryChanged) {
  ASSERT_EQ(run("register " + claim_).status, 0);
  append_verdict("CONFIRMED");
  std::ofstream(directory_.file("toy-agent.sh"), std::ios::app) << "# edited\n";
  const json claim = json::parse(run("status --json").out)["claims"][0];
  EXPECT_EQ(claim["stale"], true);
  // Changed since its verdict, and since its identity was recorded at registration.
  ASSERT_EQ(claim["stale_reasons"].size(), 2u) << claim.dump();
  EXPECT_NE(claim["stale_reasons"][0].get<std::string>().find("agent binary changed"),
            std::string::npos);
  EXPECT_NE(claim["stale_reasons"][1].get<std::string>().find("agent STALE (changed"),
            std::string::npos);
}

TEST_F(ClaimCommandsTest, StatusSaysStaleWhenTheClaimFileDiffers) {
  ASSERT_EQ(run("register " + claim_).status, 0);
  append_verdict("CONFIRMED");
  edit_claim([](json& d) { d["title"] = "Toy growth, retitled"; });
  const json claim = json::parse(run("status --json").out)["claims"][0];
  EXPECT_EQ(claim["status"], "CONFIRMED");  // verdicts are of the registered version
  EXPECT_EQ(claim["stale_reasons"], json({"claim file " + claim_ +
                                          " differs from registered version 1 (run `proofline "
                                          "amend " +
                                          claim_ + " --reason TEXT`)"}));
}

TEST_F(ClaimCommandsTest, ShowListsEveryVerdictWithItsSequenceNumber) {
  ASSERT_EQ(run("register " + claim_).status, 0);
  append_verdict("CONFIRMED");
  append_verdict("BROKEN", /*rerun_of=*/1);
  const json show = json::parse(run("show toy-growth --json").out);
  ASSERT_EQ(show["verdicts"].size(), 2u);
  EXPECT_EQ(show["verdicts"][0]["seq"], 1);
  EXPECT_EQ(show["verdicts"][0]["verdict"], "CONFIRMED");
  EXPECT_EQ(show["verdicts"][1]["seq"], 2);
  EXPECT_EQ(show["verdicts"][1]["verdict"], "BROKEN");
  EXPECT_EQ(show["verdicts"][1]["agent"], "./toy-agent.sh");
  EXPECT_EQ(show["verdicts"][1]["role"], "rebuild");
  EXPECT_EQ(show["verdicts"][1]["params"], json({{"k", 2}}));
  // The newest verdict of the job counts.
  EXPECT_EQ(show["status"]["status"], "BROKEN");
}

}  // namespace
}  // namespace proofline
