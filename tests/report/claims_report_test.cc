// CLAIMS.md structure and safety, on hand-built ledger contents.
#include "src/report/claims_report.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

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
      "### Agents",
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

}  // namespace
}  // namespace proofline::report
