// `proofline report --html` opened in a real browser: Debian's headless chromium
// loads the file, its DOM is dumped and checked (inline SVG plots, summary links to
// each claim's anchor, no script, no remote resource) and a screenshot is taken.
// Without chromium the tests are skipped, saying so.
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
  Outcome chromium(const std::string& args) {
    return shell(dir_, "HOME='" + dir_.path() + "' timeout 120 " + browser_ +
                           " --headless --no-sandbox --disable-gpu --no-first-run " + args +
                           " 'file://" + dir_.file("CLAIMS.html") + "'");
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

}  // namespace
}  // namespace proofline::cli_test
