// The markup the HTML report adds to cmark's output: the statuses' classes and the
// tables' containers, checked against hand-written HTML, and in time linear in the
// HTML's length (a summary of 10^5 claims has one status per row in one part).
#include "src/report/html_markup.h"

#include <gtest/gtest.h>

#include <string>

namespace proofline::report {
namespace {

TEST(HtmlMarkupTest, ClassifiesEachBoldStatusAndNothingElse) {
  const std::string html =
      "<strong>CONFIRMED</strong><p><strong>BROKEN</strong> and <strong>CONTESTED</strong>,"
      "<strong>INCONCLUSIVE</strong><strong>INCOMPLETE</strong></p>"
      "<strong>Note</strong> <strong>CONFIRMEDX</strong> <strong>confirmed</strong> "
      "<em>BROKEN</em> <strong>BROKEN</strong";
  EXPECT_EQ(classify_statuses(html),
            "<strong class=\"status status-confirmed\">CONFIRMED</strong><p>"
            "<strong class=\"status status-broken\">BROKEN</strong> and "
            "<strong class=\"status status-contested\">CONTESTED</strong>,"
            "<strong class=\"status status-inconclusive\">INCONCLUSIVE</strong>"
            "<strong class=\"status status-incomplete\">INCOMPLETE</strong></p>"
            "<strong>Note</strong> <strong>CONFIRMEDX</strong> <strong>confirmed</strong> "
            "<em>BROKEN</em> <strong>BROKEN</strong");
  EXPECT_EQ(classify_statuses(""), "");
  EXPECT_EQ(classify_statuses("<strong>"), "<strong>");
}

TEST(HtmlMarkupTest, WrapsEachTable) {
  EXPECT_EQ(wrap_tables("<p>a</p><table>\n<tr></tr></table><table class=x></table>b<table>"),
            "<p>a</p><div class=\"table-wrap\"><table>\n<tr></tr></table></div>"
            "<div class=\"table-wrap\"><table class=x></table></div>b<table>");
  EXPECT_EQ(wrap_tables(""), "");
}

// The summary of 2·10^4 claims is one part holding a status per row: every status
// classed, every byte else kept (the speed at that size, linear against
// quadratic, is bench/report/report_bench.cc's BM_ClassifyStatuses).
TEST(HtmlMarkupTest, ClassifiesEveryStatusOfALargeSummary) {
  constexpr int kRows = 20000;
  const std::string filler(80, 'x');
  std::string html = "<table>\n", expected = "<div class=\"table-wrap\"><table>\n";
  for (int i = 0; i < kRows; ++i) {
    const bool broken = i % 3 == 0;
    html += "<tr><td><strong>" + std::string(broken ? "BROKEN" : "CONFIRMED") +
            "</strong></td><td>" + filler + "</td></tr>\n";
    expected +=
        std::string(broken ? "<tr><td><strong class=\"status status-broken\">BROKEN"
                           : "<tr><td><strong class=\"status status-confirmed\">CONFIRMED") +
        "</strong></td><td>" + filler + "</td></tr>\n";
  }
  html += "</table>\n";
  expected += "</table></div>\n";
  EXPECT_TRUE(wrap_tables(classify_statuses(html)) == expected)
      << "the marked-up rows differ from the expected ones";
}

}  // namespace
}  // namespace proofline::report
