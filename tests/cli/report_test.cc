// CLAIMS.md as a reader meets it, from claims registered and run by the real
// programs: margins of each comparison, skeptics by their variants, amendments in
// the summary, less noise, the user's own commit, and the claim's "report" section
// (declared plot axes, refused when malformed, never part of the verdict).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"

namespace proofline::cli_test {
namespace {

// A skeptic that reports three variants, each with y growing by `last_y`.
void write_variant_skeptic(const ScratchDirectory& dir, const std::string& name, double last_y) {
  std::string variants;
  for (int i = 0; i < 3; ++i) {
    variants += std::string(i ? ", " : "") + "{\"label\": \"v" + std::to_string(i) +
                "\", \"params\": {}, \"metrics\": {\"y\": {\"x_name\": \"alpha\", \"x\": [1, 2], " +
                "\"y\": [1.0, " + std::to_string(last_y) + "]}}}";
  }
  write_file(dir.file(name), "#!/bin/sh\necho '{\"protocol\": 1, \"agent\": {\"name\": \"" + name +
                                 "\", \"version\": \"1\"}, \"metrics\": {}, \"variants\": [" +
                                 variants + "], \"checks\": []}'\n");
  ::chmod(dir.file(name).c_str(), 0755);
}

class ReportTest : public ::testing::Test {
 protected:
  std::string report() {
    const Outcome run = proofline(dir_, "report --no-plots");
    EXPECT_EQ(run.status, 0) << run.err;
    return read_file(dir_.file("CLAIMS.md"));
  }
  ScratchDirectory dir_{"cli-report"};
};

TEST_F(ReportTest, EachComparisonShowsBothSidesAndTheMargin) {
  write_agent(dir_, "doubles.sh", 2.5);  // gain = 2.5 / 1.0
  write_claim(dir_, "grows", "doubles.sh");
  ASSERT_EQ(proofline(dir_, "register grows.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  const std::string markdown = report();
  EXPECT_NE(markdown.find("confirmed: gain = 2.5 ≥ 2 (+0.5)"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("broken: gain = 2.5 &lt; 2 (−0.5)"), std::string::npos) << markdown;
}

TEST_F(ReportTest, ARuleWithoutLetsShowsItsComparisonsToo) {
  write_agent(dir_, "flat.sh", 1.5);
  write_file(dir_.file("nolet.json"),
             R"({"id": "nolet", "title": "t", "statement": "s", "metrics": {"y": "series"},
                 "rule": {"confirmed": "last(y) / first(y) >= 2", "broken": "max(y) < 2"},
                 "rebuilds": [{"agent": "./flat.sh"}], "skeptics": [], "quorum": 1})");
  ASSERT_EQ(proofline(dir_, "register nolet.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  const std::string markdown = report();
  EXPECT_NE(markdown.find("confirmed: last(y) / first(y) = 1.5 ≥ 2 (−0.5)"), std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("broken: max(y) = 1.5 &lt; 2 (+0.5)"), std::string::npos) << markdown;
}

TEST_F(ReportTest, ASkepticIsShownByWhatItsVariantsFound) {
  write_agent(dir_, "flat.sh", 1.2);
  write_variant_skeptic(dir_, "variants.sh", 1.3);
  write_claim(dir_, "skep", "flat.sh");
  std::string claim = read_file(dir_.file("skep.json"));
  claim.replace(claim.find("\"skeptics\": []"), 14,
                "\"skeptics\": [{\"agent\": \"./variants.sh\"}]");
  write_file(dir_.file("skep.json"), claim);
  ASSERT_EQ(proofline(dir_, "register skep.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  const std::string markdown = report();
  EXPECT_NE(markdown.find("skeptics\\[0\\] ./variants.sh: 3/3 variants BROKEN; refutes: no"),
            std::string::npos)
      << markdown;
  EXPECT_EQ(markdown.find("**INCONCLUSIVE**"), std::string::npos) << markdown;
}

TEST_F(ReportTest, AnAmendmentAfterAVerdictIsInTheSummaryWithTheEarlierStatus) {
  write_agent(dir_, "flat.sh", 1.2);
  write_claim(dir_, "amended", "flat.sh");
  ASSERT_EQ(proofline(dir_, "register amended.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  write_agent(dir_, "doubles.sh", 2.5);
  write_claim(dir_, "amended", "doubles.sh");
  ASSERT_EQ(proofline(dir_, "amend amended.json --reason 'agent fixed'").status, 0);
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  const std::string markdown = report();
  EXPECT_NE(markdown.find("**CONFIRMED** (amended after a verdict)"), std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("amended is at version 2 (CONFIRMED, reason: agent fixed); earlier: "
                          "version 1 was BROKEN;"),
            std::string::npos)
      << markdown;
}

TEST_F(ReportTest, NoNoiseForUnusedMetricsMissingAncestorsOrLongParams) {
  write_agent(dir_, "doubles.sh", 2.5);
  write_file(dir_.file("quiet.json"),
             R"({"id": "quiet", "title": "t", "statement": "s",
                 "metrics": {"y": "series", "extra": "scalar"},
                 "rule": {"confirmed": "last(y) >= 2", "broken": "last(y) < 2"},
                 "rebuilds": [{"agent": "./doubles.sh",
                               "params": {"a_rather_long_parameter_name": "and a long value too"}}],
                 "skeptics": [], "quorum": 1})");
  ASSERT_EQ(proofline(dir_, "register quiet.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  const std::string markdown = report();
  EXPECT_EQ(markdown.find("not reported"), std::string::npos) << markdown;
  // No claim declares ancestors: no ancestors column at all.
  EXPECT_EQ(markdown.find("with ancestors"), std::string::npos) << markdown;
  EXPECT_EQ(markdown.find("none declared"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("| see below |"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("Params of rebuilds\\[0\\] ./doubles.sh: <code>"), std::string::npos)
      << markdown;
}

TEST_F(ReportTest, ProvenanceHasTheClaimRepositoryCommitAndNoRobotModelForAShellAgent) {
  write_agent(dir_, "doubles.sh", 2.5);
  write_claim(dir_, "mine", "doubles.sh");
  ASSERT_EQ(shell(dir_,
                  "git init -q . && git add mine.json doubles.sh && git -c user.name=t -c "
                  "user.email=t@example.org commit -q -m claim")
                .status,
            0);
  const std::string commit = shell(dir_, "git rev-parse HEAD").out.substr(0, 40);
  ASSERT_EQ(proofline(dir_, "register mine.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  const std::string markdown = report();
  EXPECT_NE(markdown.find("Commit of the claim's own repository: <code>" + commit + "</code>"),
            std::string::npos)
      << markdown;
  const std::size_t row = markdown.find("| rebuilds\\[0\\] ./doubles.sh | <code class=\"hash\"",
                                        markdown.find("### Provenance"));
  ASSERT_NE(row, std::string::npos) << markdown;
  const std::string line = markdown.substr(row, markdown.find('\n', row) - row);
  EXPECT_NE(line.find("</code> | — |"), std::string::npos) << line;
}

TEST_F(ReportTest, DeclaredPlotAxesAreWrittenWithUnits) {
  write_agent(dir_, "doubles.sh", 2.5);
  write_claim(dir_, "axes", "doubles.sh",
              R"(, "report": {"plots": [{"metrics": ["y"], "title": "height over time",
                  "x": {"label": "time", "unit": "s"}, "y": {"label": "height", "unit": "m"}}]})");
  ASSERT_EQ(proofline(dir_, "register axes.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  ASSERT_EQ(proofline(dir_, "report").status, 0);
  const std::string svg = read_file(dir_.file("plots/axes--y.svg"));
  EXPECT_NE(svg.find(">time [s]<"), std::string::npos) << svg;
  EXPECT_NE(svg.find(">height [m]<"), std::string::npos) << svg;
  EXPECT_NE(svg.find("axes: height over time"), std::string::npos) << svg;
  EXPECT_EQ(svg.find("length scale"), std::string::npos) << svg;
}

TEST_F(ReportTest, TheAncestorsColumnAppearsWhenAClaimDeclaresAncestors) {
  write_agent(dir_, "doubles.sh", 2.5);
  write_claim(dir_, "base", "doubles.sh");
  write_claim(dir_, "child", "doubles.sh", R"(, "depends_on": ["base"])");
  ASSERT_EQ(proofline(dir_, "register base.json child.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  const std::string markdown = report();
  EXPECT_NE(markdown.find("| claim | status | with ancestors | rebuilds |"), std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("| **CONFIRMED** | none declared | CONFIRMED 1/1 |"), std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("| **CONFIRMED** | yes | CONFIRMED 1/1 |"), std::string::npos)
      << markdown;
}

TEST_F(ReportTest, ABadReportSectionIsRefusedNamingItsJsonPath) {
  write_agent(dir_, "doubles.sh", 2.5);
  write_claim(dir_, "badaxes", "doubles.sh",
              R"(, "report": {"plots": [{"metrics": ["y"], "x": {"unit": 1}}]})");
  const Outcome run = proofline(dir_, "register badaxes.json");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(
      run.err.find("badaxes.json: $.report.plots[0].x.unit: expected a string, found an integer"),
      std::string::npos)
      << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.file("proofline.db"))) << "nothing half-written";
}

TEST_F(ReportTest, TheReportSectionNeverReachesTheVerdict) {
  // Two claims alike but for their report section: same verdict, different hashes.
  write_agent(dir_, "doubles.sh", 2.5);
  write_claim(dir_, "plain", "doubles.sh");
  write_claim(
      dir_, "dressed", "doubles.sh",
      R"(, "report": {"plots": [{"metrics": ["y"], "y": {"label": "height", "unit": "m"}}]})");
  const Outcome plain = proofline(dir_, "register plain.json");
  const Outcome dressed = proofline(dir_, "register dressed.json");
  ASSERT_EQ(plain.status, 0) << plain.err;
  ASSERT_EQ(dressed.status, 0) << dressed.err;
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  const nlohmann::json status = nlohmann::json::parse(proofline(dir_, "status --json").out);
  std::map<std::string, std::string> verdicts;
  for (const nlohmann::json& claim : status["claims"]) verdicts[claim["id"]] = claim["status"];
  EXPECT_EQ(verdicts["plain"], "CONFIRMED") << status.dump();
  EXPECT_EQ(verdicts["dressed"], "CONFIRMED") << status.dump();
}

TEST_F(ReportTest, ReportJsonNamesTheFileTheHeadAndEveryClaim) {
  write_agent(dir_, "doubles.sh", 2.5);
  write_claim(dir_, "grows", "doubles.sh");
  ASSERT_EQ(proofline(dir_, "register grows.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run --all").status, 0);
  const Outcome text = proofline(dir_, "report --no-plots");
  EXPECT_NE(text.out.find("(1 claim, ledger head"), std::string::npos) << text.out;
  const Outcome run = proofline(dir_, "report --no-plots --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  EXPECT_EQ(out["output"], "CLAIMS.md");
  EXPECT_EQ(out["claims"].size(), 1u);
  EXPECT_EQ(out["claims"][0]["status"], "CONFIRMED");
  EXPECT_EQ(out["head"]["size"], 2);  // the registration and one verdict
}

}  // namespace
}  // namespace proofline::cli_test
