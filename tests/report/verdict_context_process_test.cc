// The real program, end to end, on what is shown beside a verdict and never changes
// it (docs/design.md §5): register refusing an explained_by that names no registered
// claim or closes a cycle; status --json and CLAIMS.md showing the stated mechanism,
// prior knowledge and the independence of rebuilds with its warning; a verdict
// decided within its metric's stated resolution reported as not decisive.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/scratch_directory.h"
#include "tests/support/shell_command.h"
#include "tests/support/toy_claim.h"

namespace proofline {
namespace {

using nlohmann::json;
using test_support::read_file;
using test_support::ScratchDirectory;
using test_support::ShellOutcome;
using test_support::write_file;

class VerdictContextTest : public ::testing::Test {
 protected:
  ShellOutcome proofline(const std::string& args) {
    return test_support::run_shell(dir_, test_support::bin("proofline") + " " + args +
                                             " --ledger '" + dir_.file("ledger.db") + "'");
  }

  // An agent printing one fixed result document.
  void agent(const std::string& name, const std::string& metrics,
             const std::string& computing_path = "") {
    const json document =
        json::parse("{\"protocol\": 1, \"agent\": {\"name\": \"" + name + "\", \"version\": \"1\"" +
                    (computing_path.empty() ? "" : ", \"computing_path\": " + computing_path) +
                    "}, \"metrics\": " + metrics + ", \"checks\": []}");
    write_file(dir_.file(name), "#!/bin/sh\ncat <<'JSON'\n" + document.dump() + "\nJSON\n");
    ::chmod(dir_.file(name).c_str(), 0755);
  }

  // The toy claim "y at least doubles" under `id`, with `rebuilds` (agent file names) and `extra`
  // keys.
  std::string claim(const std::string& id, const std::vector<std::string>& rebuilds,
                    const json& extra = json::object()) {
    json document = test_support::toy_claim_document(id);
    for (const std::string& name : rebuilds) {
      document["rebuilds"].push_back({{"agent", "./" + name}});
    }
    document.update(extra);
    write_file(dir_.file(id + ".json"), document.dump(2));
    return "'" + dir_.file(id + ".json") + "'";
  }

  std::uint64_t entries() {
    const ShellOutcome verify = proofline("verify --json");
    if (verify.status != 0) return 0;  // no ledger yet
    return json::parse(verify.out)["head"]["size"].get<std::uint64_t>();
  }

  json status_of(const std::string& id) {
    const ShellOutcome status = proofline("status --json");
    EXPECT_EQ(status.status, 0) << status.err;
    const json all = json::parse(status.out);  // outlives the loop over its claims
    for (const json& claim : all["claims"]) {
      if (claim["id"] == id) return claim;
    }
    ADD_FAILURE() << id << " not in " << status.out;
    return json();
  }

  // Exit 2 and one line (besides the notice of a signing key made for a new ledger).
  static void expect_one_line_refusal(const ShellOutcome& run, const std::string& expected) {
    EXPECT_EQ(run.status, 2) << run.out << run.err;
    std::string err = run.err;
    if (err.rfind("proofline: new signing key ", 0) == 0) err.erase(0, err.find('\n') + 1);
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << run.err;
    EXPECT_NE(err.find(expected), std::string::npos) << run.err;
  }

  ScratchDirectory dir_{"verdict-context"};
};

const std::string kSeries150 = R"({"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 1.5]}})";

TEST_F(VerdictContextTest, RegisterRefusesAnUnregisteredExplanationAndACycle) {
  agent("flat.sh", kSeries150);
  const std::string unknown = claim("outcome", {"flat.sh"}, {{"explained_by", {"mechanism"}}});
  expect_one_line_refusal(proofline("register " + unknown),
                          ": $.explained_by[0]: expected the id of a registered claim, found "
                          "\"mechanism\", which is not registered");
  EXPECT_EQ(entries(), 0u);

  const std::string a = claim("a", {"flat.sh"}, {{"explained_by", {"b"}}});
  const std::string b = claim("b", {"flat.sh"}, {{"explained_by", {"a"}}});
  expect_one_line_refusal(proofline("register " + a + " " + b),
                          ": $.explained_by[0]: expected explanations that do not lead back to "
                          "\"a\", found the cycle a -> b -> a");
  EXPECT_EQ(entries(), 0u);

  // Registered first, the mechanism may be named; then an amendment closing the
  // cycle is refused and appends nothing.
  const std::string mechanism = claim("mechanism", {"flat.sh"});
  ASSERT_EQ(proofline("register " + mechanism + " " + unknown).status, 0);
  const std::uint64_t registered = entries();
  EXPECT_EQ(registered, 2u);
  claim("mechanism", {"flat.sh"}, {{"explained_by", {"outcome"}}});
  expect_one_line_refusal(proofline("amend " + mechanism + " --reason loop"),
                          "found the cycle mechanism -> outcome -> mechanism");
  EXPECT_EQ(entries(), registered);
}

TEST_F(VerdictContextTest, StatusAndReportShowMechanismPriorKnowledgeAndIndependence) {
  // Two rebuilds declaring one computing path: one measurement under two labels.
  const std::string path =
      R"({"engine": "src/ffsm", "sampling": "alpha grid of 2", "sources": ["a.cc"]})";
  agent("same-a.sh", kSeries150, path);
  agent("same-b.sh", kSeries150, path);
  agent("flat.sh", kSeries150);
  const std::string mechanism = claim("jvbar-ceiling", {"flat.sh"});
  const std::string outcome =
      claim("com-cancellation", {"same-a.sh", "same-b.sh"},
            {{"explained_by", {"jvbar-ceiling"}},
             {"quorum", 2},
             {"prior_knowledge",
              {{"results_seen", true}, {"what", "the journal's table of sigma over alpha"}}}});
  ASSERT_EQ(proofline("register " + mechanism + " " + outcome).status, 0);
  const ShellOutcome run = proofline("run --all");
  ASSERT_EQ(run.status, 0) << run.err;

  // gain = 1.5 / 1.0 < 2 for every rebuild: BROKEN, and so is the mechanism.
  const json status = status_of("com-cancellation");
  EXPECT_EQ(status["status"], "BROKEN");
  EXPECT_EQ(status["mechanism"], json::parse(R"([{"id": "jvbar-ceiling", "status": "BROKEN"}])"));
  EXPECT_EQ(status["mechanism_text"], "stated mechanism: BROKEN (jvbar-ceiling)");
  EXPECT_EQ(status["prior_knowledge"]["design"], "exploratory");
  EXPECT_EQ(status["prior_knowledge"]["declared"]["results_seen"], true);
  EXPECT_EQ(status["independence"]["warning"], true);
  EXPECT_EQ(status["independence"]["pairs"].size(), 1u);
  EXPECT_EQ(status["independence"]["pairs"][0]["label_only"], true);
  // The mechanism itself: no explained_by, undeclared, one rebuild (no pairs).
  const json plain = status_of("jvbar-ceiling");
  EXPECT_EQ(plain["mechanism"], json::array());
  EXPECT_EQ(plain["prior_knowledge"]["design"], "undeclared");
  EXPECT_EQ(plain["independence"]["warning"], false);

  const ShellOutcome report =
      proofline("report --no-plots --output '" + dir_.file("CLAIMS.md") + "'");
  ASSERT_EQ(report.status, 0) << report.err;
  const std::string markdown = read_file(dir_.file("CLAIMS.md"));
  EXPECT_NE(markdown.find("**BROKEN** · stated mechanism: BROKEN ([jvbar-ceiling](#claim-jvbar-"
                          "ceiling))"),
            std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("- exploratory (1): [com-cancellation](#claim-com-cancellation)"),
            std::string::npos);
  EXPECT_NE(markdown.find("- undeclared (1): [jvbar-ceiling](#claim-jvbar-ceiling)"),
            std::string::npos);
  EXPECT_NE(markdown.find("The researcher's declaration (not proven by the ledger): results "
                          "**were seen** before registration — the journal's table of sigma "
                          "over alpha."),
            std::string::npos);
  EXPECT_NE(markdown.find("What the ledger proves: the current rule (version 1) was frozen at "),
            std::string::npos);
  EXPECT_NE(markdown.find("### Independence of rebuilds"), std::string::npos);
  EXPECT_NE(markdown.find("| engine | **shared**: src/ffsm |"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("**Warning**: rebuilds\\[0\\] (./same-a.sh) and rebuilds\\[1\\] "
                          "(./same-b.sh) share everything but a label"),
            std::string::npos);
}

TEST_F(VerdictContextTest, AVerdictDecidedWithinResolutionIsNotDecisive) {
  // The peak at 1.39995 ± 1e-4 may lie beyond the band's edge at 1.4; at 1.3 it may not.
  const std::string rule_extra = R"({
    "metrics": {"peak": "scalar"},
    "rule": {"confirmed": "peak >= 1.2 && peak <= 1.4", "broken": "peak < 1.2 || peak > 1.4"}})";
  agent("edge.sh", R"({"peak": {"value": 1.39995, "tolerance": 1e-4}})");
  agent("inside.sh", R"({"peak": {"value": 1.3, "tolerance": 1e-4}})");
  const std::string edge = claim("edge", {"edge.sh"}, json::parse(rule_extra));
  const std::string inside = claim("inside", {"inside.sh"}, json::parse(rule_extra));
  ASSERT_EQ(proofline("register " + edge + " " + inside).status, 0);
  ASSERT_EQ(proofline("run --all").status, 0);

  const json close = status_of("edge");
  EXPECT_EQ(close["status"], "INCONCLUSIVE");
  EXPECT_EQ(close["within_resolution"], json({"rebuilds[0]"}));
  bool named = false;
  for (const json& reason : close["reasons"]) {
    named = named ||
            reason.get<std::string>().find("decided within resolution: the rule gives CONFIRMED") !=
                std::string::npos;
  }
  EXPECT_TRUE(named) << close.dump(2);
  EXPECT_EQ(status_of("inside")["status"], "CONFIRMED");

  const ShellOutcome report =
      proofline("report --no-plots --output '" + dir_.file("CLAIMS.md") + "'");
  ASSERT_EQ(report.status, 0) << report.err;
  const std::string markdown = read_file(dir_.file("CLAIMS.md"));
  EXPECT_NE(markdown.find("decided within resolution"), std::string::npos);
  EXPECT_NE(markdown.find("peak = 1.4 ± 0.0001"), std::string::npos) << markdown;
}

}  // namespace
}  // namespace proofline
