// `proofline report --html` opened in a real browser: Debian's headless chromium
// loads the file, its DOM is dumped and checked (inline SVG plots, summary links to
// each claim's anchor, no script, no remote resource) and a screenshot is taken.
// The layout is measured by the browser itself: a copy of the report with a probe
// script appended reports every element wider than the viewport (outside a
// scrolling container) and each claim's status elements. Without chromium the tests
// are skipped, saying so.
#include <gtest/gtest.h>

#include <regex>

#include "tests/cli/cli_run.h"

namespace proofline::cli_test {
namespace {

std::string chromium_binary() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    if (std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0) {
      return name;
    }
  }
  return "";
}

class HtmlReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    browser_ = chromium_binary();
    if (browser_.empty())
      GTEST_SKIP() << "chromium is not installed (scripts/bootstrap installs it)";
    write_agent(dir_, "doubles.sh", 2.5);
    write_agent(dir_, "flat.sh", 1.2);
    write_claim(dir_, "grows", "doubles.sh");
    write_claim(dir_, "stays", "flat.sh");
    ASSERT_EQ(proofline(dir_, "register grows.json stays.json").status, 0);
    ASSERT_EQ(proofline(dir_, "run --all").status, 0);
    const Outcome run = proofline(dir_, "report --html");
    ASSERT_EQ(run.status, 0) << run.err;
  }
  Outcome chromium(const std::string& args, const std::string& file = "CLAIMS.html") {
    return shell(dir_, "HOME='" + dir_.path() + "' timeout 120 " + browser_ +
                           " --headless --no-sandbox --disable-gpu --no-first-run "
                           "--disable-background-networking --disable-extensions " +
                           args + " 'file://" + dir_.file(file) + "'");
  }
  std::string browser_;
  ScratchDirectory dir_{"cli-html"};
};

TEST_F(HtmlReportTest, TheBrowsersDomHasInlinePlotsClaimLinksAndNoScripts) {
  const Outcome dom = chromium("--dump-dom");
  ASSERT_EQ(dom.status, 0) << dom.err;
  const std::string& html = dom.out;
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  for (const char* id : {"grows", "stays"}) {
    EXPECT_NE(html.find(std::string("href=\"#claim-") + id + "\""), std::string::npos) << id;
    EXPECT_NE(html.find(std::string("id=\"claim-") + id + "\""), std::string::npos) << id;
  }
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_FALSE(std::regex_search(html, std::regex("(src|href)=\"(https?:)?//")));
  EXPECT_NE(html.find("gain = 2.5 ≥ 2 (+0.5)"), std::string::npos);
  EXPECT_EQ(html.find("plots/"), std::string::npos) << "a plot still points to a file";
}

TEST_F(HtmlReportTest, TheBrowserRendersAScreenshotOfThePage) {
  const Outcome shot =
      chromium("--window-size=1200,1600 --screenshot='" + dir_.file("shot.png") + "'");
  ASSERT_EQ(shot.status, 0) << shot.err;
  const std::string png = read_file(dir_.file("shot.png"));
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // IHDR: width and height, big-endian, at bytes 16..23.
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) |
           (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 1200u);
  EXPECT_EQ(be32(20), 1600u);
  EXPECT_GT(png.size(), 20000u) << "a blank page compresses to almost nothing";
}

// The probe: every element whose right edge passes the viewport, unless a scrolling
// container holds it (that container is measured itself); each claim's status
// elements by class; and the width the page scrolls to. Written into the DOM, which
// --dump-dom prints after the script ran.
constexpr const char* kLayoutProbe = R"js(<script>
window.addEventListener('load', () => {
  const width = document.documentElement.clientWidth;
  const wide = [];
  for (const el of document.body.querySelectorAll('*')) {
    let clipped = false;
    for (let p = el.parentElement; p && p !== document.body; p = p.parentElement) {
      const overflow = getComputedStyle(p).overflowX;
      if (overflow === 'auto' || overflow === 'scroll' || overflow === 'hidden') clipped = true;
    }
    if (clipped) continue;
    const box = el.getBoundingClientRect();
    if (box.width > 0 && box.right > width + 1) wide.push(el.tagName + '.' + el.className);
  }
  const claims = [];
  for (const a of document.querySelectorAll('a[href^="#claim-"]:not(.permalink)')) {
    const id = a.getAttribute('href').slice(7);
    const badge = document.querySelectorAll('#status-' + CSS.escape(id));
    const classes = badge.length ? [...badge[0].classList].filter(c => c.startsWith('status-')) : [];
    const link = document.querySelectorAll('a.permalink[href="#claim-' + id + '"]').length;
    claims.push(id + ':' + badge.length + ':' + classes.join('+') + ':' +
                (badge.length ? badge[0].textContent : '') + ':' + link);
  }
  const out = document.createElement('pre');
  out.id = 'probe';
  out.textContent = 'scroll=' + document.documentElement.scrollWidth + ' width=' + width +
      '\nwide=' + wide.join(',') + '\nclaims=' + claims.join(',') + '\n';
  document.body.appendChild(out);
});
</script>)js";

TEST_F(HtmlReportTest, NothingIsWiderThanTheViewportAndEachClaimHasOneStatusClass) {
  // A claim whose long params and title make wide tables.
  write_agent(dir_, "wide.sh", 3.0);
  write_claim(dir_, "wide", "wide.sh",
              ", \"study\": {\"a_very_long_parameter_name_for_a_wide_table\": "
              "\"a-value-without-any-place-to-break-it-0123456789abcdefghijklmnopqrstuvwxyz\"}");
  ASSERT_EQ(proofline(dir_, "register wide.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run").status, 0);
  ASSERT_EQ(proofline(dir_, "report --html").status, 0);
  const std::string html = read_file(dir_.file("CLAIMS.html"));
  write_file(dir_.file("probe.html"),
             html.substr(0, html.rfind("</body>")) + kLayoutProbe + "</body>\n</html>\n");
  for (const char* size : {"800,1000", "1400,1000"}) {
    const Outcome dom =
        chromium(std::string("--window-size=") + size + " --virtual-time-budget=5000 --dump-dom",
                 "probe.html");
    ASSERT_EQ(dom.status, 0) << dom.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(dom.out, m,
                                  std::regex("scroll=(\\d+) width=(\\d+)\nwide=([^\n]*)"
                                             "\nclaims=([^\n]*)")))
        << dom.out.substr(dom.out.size() > 2000 ? dom.out.size() - 2000 : 0);
    EXPECT_EQ(m[1].str(), m[2].str()) << size << ": the page scrolls sideways";
    EXPECT_EQ(m[3].str(), "") << size << ": wider than the viewport";
    const std::string claims = m[4].str();
    EXPECT_NE(claims.find("grows:1:status-confirmed:CONFIRMED:1"), std::string::npos) << claims;
    EXPECT_NE(claims.find("stays:1:status-broken:BROKEN:1"), std::string::npos) << claims;
    EXPECT_NE(claims.find("wide:1:status-confirmed:CONFIRMED:1"), std::string::npos) << claims;
  }
  // Hashes and times: unbreakable, short, the full value on hover.
  EXPECT_TRUE(std::regex_search(html, std::regex("<code class=\"hash\" title=\"[0-9a-f]{64}\">"
                                                 "[0-9a-f]{12}</code>")));
  EXPECT_TRUE(std::regex_search(
      html, std::regex("<span class=\"time\" title=\"\\d{4}-\\d\\d-\\d\\dT[^\"]+Z\">\\d{4}-\\d\\d-"
                       "\\d\\d \\d\\d:\\d\\d:\\d\\d</span>")));
  std::size_t tables = 0, wrapped = 0;
  for (std::size_t at = html.find("<table"); at != std::string::npos;
       at = html.find("<table", at + 1))
    ++tables;
  for (std::size_t at = html.find("<div class=\"table-wrap\"><table"); at != std::string::npos;
       at = html.find("<div class=\"table-wrap\"><table", at + 1))
    ++wrapped;
  EXPECT_GT(tables, 0u);
  EXPECT_EQ(wrapped, tables) << "every table scrolls in its own container";
}

// The summary at the top: counts by status, and the claims that changed since the
// report this one replaces (its ledger size is in the file).
TEST_F(HtmlReportTest, TheSummaryCountsStatusesAndNamesWhatChangedSinceThePreviousReport) {
  const std::string first = read_file(dir_.file("CLAIMS.html"));
  EXPECT_NE(first.find("2 claims · 1 CONFIRMED · 1 BROKEN"), std::string::npos);
  write_agent(dir_, "later.sh", 3.0);
  write_claim(dir_, "later", "later.sh");
  ASSERT_EQ(proofline(dir_, "register later.json").status, 0);
  ASSERT_EQ(proofline(dir_, "run").status, 0);
  ASSERT_EQ(proofline(dir_, "report --html").status, 0);
  const std::string second = read_file(dir_.file("CLAIMS.html"));
  EXPECT_NE(second.find("3 claims · 2 CONFIRMED · 1 BROKEN"), std::string::npos);
  EXPECT_NE(second.find("Changed since the previous report (ledger size 4 → 6)"), std::string::npos)
      << second.substr(0, 3000);
  EXPECT_NE(second.find("<a href=\"#claim-later\">later</a>: new → CONFIRMED"), std::string::npos)
      << second.substr(0, 3000);
  ASSERT_EQ(proofline(dir_, "report --html").status, 0);
  EXPECT_NE(read_file(dir_.file("CLAIMS.html")).find("No claim changed since the previous report"),
            std::string::npos);
}

}  // namespace
}  // namespace proofline::cli_test
