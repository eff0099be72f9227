// `proofline demo` end to end on the shipped claims and the embedded default model,
// with its verdicts read back through `proofline status --json` and the ledger
// checked with `proofline verify`, as a user would.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "src/common/json_file.h"
#include "tests/support/build_paths.h"
#include "tests/support/spawn.h"

namespace proofline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Outcome {
  int status = -1;
  std::string out;
};

// Runs bin/PROGRAM with `args` (no shell), stdout captured through a file.
Outcome run(const std::string& program, const std::vector<std::string>& args,
            const fs::path& scratch) {
  const std::string executable = std::string(proofline::test_paths::bin_dir()) + "/" + program;
  const std::string out_file = (scratch / "stdout.txt").string();
  Outcome outcome;
  const pid_t pid = test_support::spawn_program(executable, args, {"", out_file, ""});
  if (pid >= 0) outcome.status = test_support::exit_code(test_support::wait_for_status(pid));
  std::ifstream in(out_file);
  std::ostringstream text;
  text << in.rdbuf();
  outcome.out = text.str();
  return outcome;
}

class DemoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::path(::testing::TempDir()) / ("proofline-demo-test-" + std::to_string(getpid()));
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  void TearDown() override { fs::remove_all(scratch_); }
  fs::path scratch_;
};

std::vector<std::string> shipped_claim_ids() {
  std::vector<std::string> ids;
  for (const auto& entry :
       fs::directory_iterator(fs::path(proofline::test_paths::source_dir()) / "claims")) {
    if (entry.path().extension() == ".json") {
      ids.push_back(read_json_file(entry.path().string())["id"].get<std::string>());
    }
  }
  return ids;
}

TEST_F(DemoTest, EveryShippedClaimGetsADecisiveStatusAndTheReportShowsIt) {
  const fs::path dir = scratch_ / "demo";
  const Outcome demo = run("proofline", {"demo", "--dir", dir.string()}, scratch_);
  ASSERT_EQ(demo.status, 0) << demo.out;

  const std::string ledger = (dir / "proofline.db").string();
  const Outcome status = run("proofline", {"status", "--json", "--ledger", ledger}, scratch_);
  ASSERT_EQ(status.status, 0) << status.out;
  const json statuses = json::parse(status.out);

  std::map<std::string, json> by_id;
  for (const json& claim : statuses["claims"]) by_id[claim["id"]] = claim;
  std::ifstream report_file(dir / "CLAIMS.md");
  std::stringstream report;
  report << report_file.rdbuf();
  for (const std::string& id : shipped_claim_ids()) {
    ASSERT_TRUE(by_id.count(id)) << id << " was not registered by the demo";
    const json& claim = by_id[id];
    // Every job ran and was judged: no claim is left INCOMPLETE by an ERROR.
    EXPECT_NE(claim["status"], "INCOMPLETE") << id << ": " << claim.dump();
    EXPECT_EQ(claim["rebuilds"]["total"].get<int>() > 0, true) << id;
    EXPECT_FALSE(claim["stale"].get<bool>()) << id << ": " << claim.dump();
    EXPECT_NE(report.str().find("\n## " + id + ": "), std::string::npos) << id;
    EXPECT_NE(report.str().find("| **" + claim["status"].get<std::string>() + "** |"),
              std::string::npos)
        << id;
  }
  EXPECT_EQ(run("proofline", {"verify", "--ledger", ledger}, scratch_).status, 0);

  // The journal's six original verdicts (journal 000_aa07ca4e707e9cbb, its verdict
  // table), and com-cancellation's 0/3 skeptics refuting with its stated mechanism
  // shown beside the verdict, never changing it (issue 22 §1).
  const std::map<std::string, std::string> journal = {{"determinant-factorization", "CONFIRMED"},
                                                      {"neutral-singular", "CONFIRMED"},
                                                      {"elbow-law", "CONFIRMED"},
                                                      {"overfold", "CONFIRMED"},
                                                      {"com-cancellation", "BROKEN"},
                                                      {"lengthening-never-helps", "BROKEN"}};
  for (const auto& [id, verdict] : journal) {
    ASSERT_TRUE(by_id.count(id)) << id;
    EXPECT_EQ(by_id[id]["status"], verdict) << id << ": " << by_id[id].dump();
  }
  const json& com = by_id["com-cancellation"];
  EXPECT_EQ(com["skeptics"]["refuted"], 0) << com.dump();
  EXPECT_EQ(com["skeptics"]["total"], 3) << com.dump();
  ASSERT_EQ(com["mechanism"].size(), 1u) << com.dump();
  EXPECT_EQ(com["mechanism"][0]["id"], "jvbar-ceiling");
  EXPECT_EQ(com["mechanism"][0]["status"], by_id["jvbar-ceiling"]["status"]);
  // The demo's summary and plain `status` show both parts on the claim's line.
  const std::string mechanism =
      "stated mechanism: " + by_id["jvbar-ceiling"]["status"].get<std::string>() +
      " (jvbar-ceiling)";
  EXPECT_EQ(com["mechanism_text"], mechanism) << com.dump();
  const auto line_of = [](const std::string& text, const std::string& prefix) {
    const std::size_t at = text.find(prefix);
    return at == std::string::npos ? std::string() : text.substr(at, text.find('\n', at) - at);
  };
  EXPECT_NE(line_of(demo.out, "  com-cancellation: ").find(" · " + mechanism), std::string::npos)
      << demo.out;
  const Outcome plain = run("proofline", {"status", "--ledger", ledger}, scratch_);
  EXPECT_NE(line_of(plain.out, "com-cancellation: ").find(" · " + mechanism), std::string::npos)
      << plain.out;
  // Every shipped claim but the toy declares what was known when it was registered.
  for (const std::string& id : shipped_claim_ids()) {
    if (id == "toy-growth") continue;
    EXPECT_NE(by_id[id]["prior_knowledge"]["design"], "undeclared") << id;
  }
}

TEST_F(DemoTest, ShippedAmendmentsKeepVersionOneAndRecordTheirReason) {
  const fs::path dir = scratch_ / "demo";
  ASSERT_EQ(run("proofline", {"demo", "--dir", dir.string()}, scratch_).status, 0);
  const std::string ledger = (dir / "proofline.db").string();
  const fs::path claims = fs::path(proofline::test_paths::source_dir()) / "claims";
  int amendments = 0;
  for (const auto& entry : fs::directory_iterator(claims / "amendments")) {
    if (entry.path().extension() != ".json") continue;
    ++amendments;
    const std::string id = read_json_file(entry.path().string())["id"];
    // ID.vN.json is version N; version 1 is the shipped claim file as it is in git.
    const std::string stem = entry.path().stem().string();  // "ID.vN"
    const std::size_t n = std::stoul(stem.substr(stem.rfind(".v") + 2));
    ASSERT_GE(n, 2u) << entry.path();
    const Outcome show = run("proofline", {"show", id, "--json", "--ledger", ledger}, scratch_);
    ASSERT_EQ(show.status, 0) << show.out;
    const json versions = json::parse(show.out)["versions"];
    ASSERT_GE(versions.size(), n) << id;
    EXPECT_EQ(versions[0]["source_path"], (claims / (id + ".json")).string()) << id;
    EXPECT_EQ(versions[0]["reason"], "") << id;
    EXPECT_EQ(versions[n - 1]["version"], n) << id;
    EXPECT_EQ(versions[n - 1]["previous_hash"], versions[n - 2]["hash"]) << id;
    std::ifstream reason_file(fs::path(entry.path()).replace_extension(".reason"));
    std::stringstream reason;
    reason << reason_file.rdbuf();
    EXPECT_EQ(versions[n - 1]["reason"], reason.str()) << id;
    EXPECT_NE(versions[0]["rule"], json()) << id;
  }
  EXPECT_GE(amendments, 2);
}

TEST_F(DemoTest, RerunningTheDemoRecordsNothingNew) {
  const fs::path dir = scratch_ / "demo";
  ASSERT_EQ(run("proofline", {"demo", "--dir", dir.string()}, scratch_).status, 0);
  const std::string ledger = (dir / "proofline.db").string();
  const Outcome first = run("proofline", {"head", "--ledger", ledger}, scratch_);
  ASSERT_EQ(run("proofline", {"demo", "--dir", dir.string()}, scratch_).status, 0);
  const Outcome second = run("proofline", {"head", "--ledger", ledger}, scratch_);
  EXPECT_EQ(first.out, second.out);
}

}  // namespace
}  // namespace proofline
