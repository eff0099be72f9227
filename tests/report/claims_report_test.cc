// CLAIMS.md structure and safety, on hand-built ledger contents.
#include "src/report/claims_report.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "src/common/error.h"
#include "tests/support/report_fixture.h"

namespace proofline::report {
namespace {

namespace fs = std::filesystem;
std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ClaimsReport, HasEverySectionInOrder) {
  const RenderedReport report = render_claims_report(sample_input("c", "T", "S"));
  const std::vector<std::string> sections = {
      "# Claims report",
      "## Summary",
      "## c: T <a class=\"permalink\" href=\"#claim-c\" title=\"Link to this claim\">¶</a>",
      "### Rule",
      "### Prior knowledge",
      "### Agents",
      "### Independence of rebuilds",
      "### Measurements",
      "### Skeptic variants",
      "### Plots",
      "### Provenance",
      "## Ledger"};
  std::size_t at = 0;
  for (const std::string& section : sections) {
    const std::size_t found = ("\n" + report.markdown).find("\n" + section + "\n", at);
    ASSERT_NE(found, std::string::npos) << section << " missing or out of order";
    at = found + 1;
  }
}

TEST(ClaimsReport, AlphaTableHasOneRowPerPointAndAColumnPerSeries) {
  const RenderedReport report = render_claims_report(sample_input("c", "T", "S"));
  EXPECT_NE(report.markdown.find("| alpha | gamma\\_over\\_arm | sigma\\_arm | sigma\\_gamma |"),
            std::string::npos)
      << report.markdown;
  EXPECT_NE(report.markdown.find("| 1.5 | 0.69 | 0.045 | 0.03 |"), std::string::npos);
  EXPECT_NE(report.markdown.find("k = 0.107"), std::string::npos);
}

TEST(ClaimsReport, TablesKeepTheirColumnCount) {
  const RenderedReport report =
      render_claims_report(sample_input("c", "a | b", "pipe | in ` statement\nnew line"));
  std::istringstream lines(report.markdown);
  std::string line;
  int columns = -1;
  // Every row of a table has as many unescaped '|' as its header.
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] != '|') {
      columns = -1;
      continue;
    }
    int bars = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '|' && (i == 0 || line[i - 1] != '\\')) ++bars;
    }
    if (columns < 0) columns = bars;
    EXPECT_EQ(bars, columns) << line;
  }
}

TEST(ClaimsReport, HostileClaimTextRendersAsText) {
  const std::string hostile =
      "x | y `code` <script>alert(1)</script>\nsecond line [link](http://e)";
  const RenderedReport report = render_claims_report(sample_input("c", hostile, hostile));
  EXPECT_EQ(report.markdown.find("<script>"), std::string::npos);
  EXPECT_NE(report.markdown.find("&lt;script&gt;"), std::string::npos);
  EXPECT_EQ(report.markdown.find("`code`"), std::string::npos);
  EXPECT_EQ(report.markdown.find("[link](http"), std::string::npos);
  EXPECT_EQ(report.markdown.find("\nsecond line"), std::string::npos);
}

TEST(ClaimsReport, MarkdownTextEscapesEveryActiveCharacter) {
  EXPECT_EQ(markdown_text("a|b"), "a\\|b");
  EXPECT_EQ(markdown_text("`x`"), "\\`x\\`");
  EXPECT_EQ(markdown_text("<b>&"), "&lt;b&gt;&amp;");
  EXPECT_EQ(markdown_text("l1\r\nl2\nl3"), "l1 l2 l3");
  EXPECT_EQ(markdown_text("*_[]#\\"), "\\*\\_\\[\\]\\#\\\\");
}

TEST(ClaimsReport, WrittenReportLinksOnlyToPlotsThatExist) {
  const fs::path dir = fs::path(::testing::TempDir()) / "claims_report_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_claims_report((dir / "CLAIMS.md").string(), sample_input("c", "T", "S"));
  const std::string markdown = read(dir / "CLAIMS.md");
  const std::regex image(R"(!\[[^\]]*\]\(([^)]+)\))");
  int links = 0;
  for (auto it = std::sregex_iterator(markdown.begin(), markdown.end(), image);
       it != std::sregex_iterator(); ++it) {
    const fs::path plot = dir / (*it)[1].str();
    ASSERT_TRUE(fs::exists(plot)) << plot;
    const std::string svg = read(plot);
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    // Without a "report" section the x axis says what the agent called x, no more.
    EXPECT_NE(svg.find(">alpha</text>"), std::string::npos) << "x axis label";
    EXPECT_EQ(svg.find("length scale"), std::string::npos) << "an x axis label made up";
    EXPECT_NE(svg.find("rebuild-0"), std::string::npos) << "legend names the agent";
    ++links;
  }
  // One generic figure per series metric: sigma_arm, sigma_gamma, gamma_over_arm.
  EXPECT_EQ(links, 3);
}

TEST(ClaimsReport, AStaleAgentIsNamedInTheStateLineTheSummaryAndTheProvenance) {
  ReportInput input = sample_input("c", "T", "S");
  ClaimStatus& status = input.statuses.front();
  const std::string plain = render_claims_report(input).markdown;
  EXPECT_EQ(plain.find("moved or changed since registration"), std::string::npos);
  EXPECT_EQ(plain.find("not the registered"), std::string::npos);

  claims::AgentCheck check;
  check.at = "$.rebuilds[1].agent";
  check.label = "rebuilds[1]";
  check.agent = "rebuild-1";
  check.state = claims::AgentState::kChanged;
  check.registered =
      claims::AgentIdentity{check.at, check.agent, true, "/bin/rebuild-1", std::string(64, 'd')};
  check.current =
      claims::AgentIdentity{check.at, check.agent, true, "/bin/rebuild-1", std::string(64, 'b')};
  status.agents = {check};
  status.stale = status.stale_agent = true;
  status.stale_reasons = {"rebuilds[1] (rebuild-1) agent STALE (changed since registration)"};
  const std::string report = render_claims_report(input).markdown;
  EXPECT_NE(report.find("version 1, **stale** (an agent moved or changed since registration)."),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("| yes, agent |"), std::string::npos) << report;
  EXPECT_NE(report.find("- stale: rebuilds\\[1\\] (rebuild-1) agent STALE"), std::string::npos)
      << report;
  // rebuilds[1]'s verdict was produced by bbbb…, not the registered dddd…; rebuilds[0] has
  // no recorded identity here, so nothing is said about it.
  // Each hash short, the full value on hover.
  EXPECT_NE(report.find("<code class=\"hash\" title=\"" + std::string(64, 'b') + "\">" +
                        std::string(12, 'b') +
                        "</code> (not the registered <code class=\"hash\" title=\"" +
                        std::string(64, 'd') + "\">" + std::string(12, 'd') + "</code>)"),
            std::string::npos)
      << report;
  EXPECT_EQ(report.find("not the registered"), report.rfind("not the registered"));
}

TEST(ClaimsReport, LedgerHeadIsPrintedWithTheVerifyCommand) {
  ReportInput input = sample_input("c", "T", "S");
  input.head.root[0] = 0xab;
  const RenderedReport report = render_claims_report(input);
  EXPECT_NE(report.markdown.find("--head 4:ab00"), std::string::npos);
}

TEST(ClaimsReport, AThousandClaimsAllRender) {
  const ReportInput input = many_claims(1000);
  ReportOptions options;
  options.plots = false;  // plot rendering is measured in bench/report
  const RenderedReport report = render_claims_report(input, options);
  for (int i = 0; i < 1000; i += 111) {
    EXPECT_NE(report.markdown.find("## c" + std::to_string(i) + ": T"), std::string::npos);
  }
}

// The verdict and its stated mechanism, both parts, in the summary and the section.
TEST(ClaimsReport, TheStatedMechanismIsShownBesideTheVerdict) {
  ReportInput input = sample_input("com-cancellation", "T", "S");
  input.statuses[0].mechanism = {{"jvbar-ceiling", claims::ClaimState::kBroken}};
  const std::string markdown = render_claims_report(input).markdown;
  const std::string both =
      "**BROKEN** · stated mechanism: BROKEN ([jvbar-ceiling](#claim-jvbar-ceiling))";
  const std::size_t summary = markdown.find("## Summary");
  const std::size_t section = markdown.find("## com-cancellation: T");
  ASSERT_NE(section, std::string::npos);
  EXPECT_NE(markdown.find("| " + both, summary), std::string::npos) << markdown;
  EXPECT_LT(markdown.find("| " + both, summary), section);
  // The section's state line carries the status badge, then the same mechanism.
  EXPECT_NE(markdown.find(both.substr(std::string("**BROKEN**").size()) + " — rebuilds BROKEN 2/2",
                          section),
            std::string::npos)
      << markdown.substr(section);
  // Without explained_by there is no mechanism text at all.
  EXPECT_EQ(render_claims_report(sample_input("c", "T", "S")).markdown.find("stated mechanism"),
            std::string::npos);
}

TEST(ClaimsReport, PriorKnowledgeSeparatesTheLedgersProofFromTheDeclaration) {
  ReportInput input = sample_input("c", "T", "S");
  PriorKnowledgeStatus& prior = input.statuses[0].prior;
  prior.declared = claims::PriorKnowledge{true, "values | printed in the README"};
  prior.rule = {2, 7, "2026-12-13T09:00:00Z"};
  prior.first_verdict_seq = 9;
  prior.first_verdict_time = "2026-12-13T09:30:00Z";
  prior.design = Design::kExploratory;
  prior.why = "the researcher declares results were seen before registration";
  const std::string markdown = render_claims_report(input).markdown;
  EXPECT_NE(markdown.find("What the ledger proves: the current rule (version 2) was frozen at "
                          "2026-12-13T09:00:00Z (ledger entry 7), before its first verdict at "
                          "2026-12-13T09:30:00Z (ledger entry 9)."),
            std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("The researcher's declaration (not proven by the ledger): results "
                          "**were seen** before registration — values \\| printed in the README."),
            std::string::npos);
  EXPECT_NE(markdown.find("- exploratory (1): [c](#claim-c)"), std::string::npos);
  EXPECT_NE(markdown.find("- confirmatory (0): none"), std::string::npos);
}

TEST(ClaimsReport, TheIndependenceTableShowsWhatRebuildsShareAndWarns) {
  // sample_input's two rebuilds run the same executable on the same model and
  // declare no computing path: one measurement under two labels.
  ReportInput input = sample_input("c", "T", "S");
  std::string markdown = render_claims_report(input).markdown;
  EXPECT_NE(markdown.find("| aspect | rebuilds\\[0\\] (rebuild-0) × rebuilds\\[1\\] (rebuild-1) |"),
            std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("| executable | **shared**: bbbbbbbbbbbb |"), std::string::npos);
  EXPECT_NE(markdown.find("| engine | not declared: — / — |"), std::string::npos);
  EXPECT_NE(markdown.find("**Warning**: rebuilds\\[0\\] (rebuild-0) and rebuilds\\[1\\] "
                          "(rebuild-1) share everything but a label"),
            std::string::npos);
  EXPECT_NE(markdown.find("**Rebuilds that are not independent**"), std::string::npos);

  // Declared different engines: a table without a warning.
  input.statuses[0].jobs[0].verdict->record.provenance.computing_path = {{"engine", "mujoco"}};
  input.statuses[0].jobs[1].verdict->record.provenance.computing_path = {{"engine", "src/ffsm"}};
  markdown = render_claims_report(input).markdown;
  EXPECT_NE(markdown.find("| engine | different: mujoco / src/ffsm |"), std::string::npos);
  EXPECT_EQ(markdown.find("**Warning**"), std::string::npos);
  EXPECT_EQ(markdown.find("not independent"), std::string::npos);
}

// The report section is the claim loader's, parsed once; a malformed stored one is an
// error naming the entry, never the generic plots.
TEST(ClaimsReport, AMalformedStoredReportSectionIsAnErrorNotTheGenericPlots) {
  ReportInput input = sample_input("c", "T", "S");
  input.contents.claims[0].versions[0].document["metrics"] = {{"sigma_arm", "series"}};
  input.contents.claims[0].versions[0].document["report"] = {
      {"plots", {{{"metrics", {"sigma_arm"}}, {"x", 3}}}}};
  try {
    render_claims_report(input);
    FAIL() << "a malformed section was rendered";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "ledger entry 0 (claim \"c\"): $.report.plots[0].x: expected an object, found an "
              "integer");
  }
  // With the loader's Claim given, its typed section is used: one titled figure for
  // sigma_arm, generic ones for the other two series.
  claims::Claim claim;
  claim.id = "c";
  claim.metrics = {{"sigma_arm", rules::MetricKind::kSeries},
                   {"sigma_gamma", rules::MetricKind::kSeries},
                   {"gamma_over_arm", rules::MetricKind::kSeries}};
  PlotSpec plot;
  plot.metrics = {"sigma_arm"};
  plot.title = "typed title";
  claim.report.plots = {plot};
  input.claims.emplace("c", claim);
  const std::string markdown = render_claims_report(input).markdown;
  EXPECT_NE(markdown.find("typed title"), std::string::npos) << markdown;
}

TEST(ClaimsReport, StatedTolerancesAndResolutionsAreShownWithTheMeasurements) {
  ReportInput input = sample_input("c", "T", "S");
  nlohmann::json& metrics = input.statuses[0].jobs[0].verdict->record.metrics;
  metrics["peak"] = {{"value", 1.3}, {"tolerance", 1e-4}};
  metrics["sigma_arm"]["resolution"] = {{"x", 0.05}, {"y", 1e-9}};
  const std::string markdown = render_claims_report(input).markdown;
  EXPECT_NE(markdown.find("Stated resolution: peak ± 0.0001; sigma\\_arm: x ± 0.05, y ± 1e-09."),
            std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("peak = 1.3 ± 0.0001"), std::string::npos);
  // The other rebuild states none: no line for it.
  EXPECT_EQ(markdown.find("Stated resolution", markdown.find("#### rebuilds\\[1\\]")),
            std::string::npos);
}

}  // namespace
}  // namespace proofline::report
