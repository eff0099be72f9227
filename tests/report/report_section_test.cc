// The claim's "report" section: what it accepts and, for what it refuses, the one
// line naming the JSON path.
#include "src/claims/report_section.h"

#include <gtest/gtest.h>

#include "src/common/error.h"

namespace proofline::report {
namespace {

using nlohmann::json;

const rules::MetricDeclarations kMetrics = {{"sigma_arm", rules::MetricKind::kSeries},
                                            {"sigma_gamma", rules::MetricKind::kSeries},
                                            {"k", rules::MetricKind::kScalar}};

std::string error_of(const std::string& section) {
  try {
    read_report_section(JsonReader(json::parse(section), "c.json", JsonPath().key("report")),
                        kMetrics);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

TEST(ReportSection, ReadsEveryKey) {
  const ReportSection section = read_report_section(
      JsonReader(json::parse(R"js({"plots": [{"metrics": ["sigma_arm", "sigma_gamma"], "title": "t",
        "x": {"param": "alpha", "label": "arm length scale α", "unit": "1", "log": false},
        "y": {"label": "σ_min", "unit": "m/s per rad/s", "log": true},
        "legend": {"sigma_arm": "σ_min(J)"}, "group_by": "mass_law"
}]
})js"),
                 "c.json", JsonPath().key("report")),
      kMetrics);
  ASSERT_EQ(section.plots.size(), 1u);
  const PlotSpec& plot = section.plots[0];
  EXPECT_EQ(plot.metrics, (std::vector<std::string>{"sigma_arm", "sigma_gamma"}));
  EXPECT_EQ(plot.x.param, "alpha");
  EXPECT_EQ(plot.x.label, "arm length scale α");
  EXPECT_EQ(plot.x.unit, "1");
  EXPECT_EQ(plot.x.log, false);
  EXPECT_EQ(plot.y.log, true);
  EXPECT_EQ(plot.legend.at("sigma_arm"), "σ_min(J)");
  EXPECT_EQ(plot.group_by, "mass_law");
  EXPECT_EQ(section.plot_of("sigma_gamma"), &plot);
  EXPECT_EQ(section.plot_of("k"), nullptr);
}

TEST(ReportSection, AnEmptySectionIsAllGeneric) {
  EXPECT_TRUE(
      read_report_section(JsonReader(json::object(), "c.json", JsonPath().key("report")), kMetrics)
          .plots.empty());
}

TEST(ReportSection, RefusalsNameTheJsonPath) {
  EXPECT_EQ(error_of("[]"), "c.json: $.report: expected an object, found an array");
  EXPECT_EQ(error_of(R"js({"plot": []})js"),
            "c.json: $.report.plot: expected one of the keys plots, found an unknown key \"plot\"");
  EXPECT_EQ(error_of(R"js({"plots": [{"title": "t"}]})js"),
            "c.json: $.report.plots[0]: expected the key \"metrics\", found no such key");
  EXPECT_EQ(error_of(R"js({"plots": [{"metrics": ["k"]}]})js"),
            "c.json: $.report.plots[0].metrics[0]: expected a declared series metric, found \"k\"");
  EXPECT_EQ(error_of(R"js({"plots": [{"metrics": ["sigma_arm"], "x": {"unit": 1}}]})js"),
            "c.json: $.report.plots[0].x.unit: expected a string, found an integer");
  EXPECT_EQ(error_of(R"js({"plots": [{"metrics": ["sigma_arm"], "y": {"param": "alpha"}}]})js"),
            "c.json: $.report.plots[0].y.param: expected one of the keys label, unit, log, found "
            "an unknown key \"param\"");
  EXPECT_EQ(error_of(R"js({"plots": [{"metrics": ["sigma_arm"], "y": {"log": "yes"}}]})js"),
            "c.json: $.report.plots[0].y.log: expected true or false, found a string");
  EXPECT_EQ(
      error_of(R"js({"plots": [{"metrics": ["sigma_arm"], "legend": {"sigma_gamma": "g"}}]})js"),
      "c.json: $.report.plots[0].legend.sigma_gamma: expected one of this plot's metrics, "
      "found \"sigma_gamma\"");
  EXPECT_EQ(error_of(R"js({"plots": [{"metrics": ["sigma_arm"]}, {"metrics": ["sigma_arm"]}]})js"),
            "c.json: $.report.plots[1].metrics[0]: expected each metric in one plot, found "
            "\"sigma_arm\" already at $.report.plots[0].metrics[0]");
}

TEST(ReportSection, ARegisteredDocumentWithoutTheSectionIsAllGeneric) {
  EXPECT_TRUE(
      report_section_of(json::parse(R"js({"metrics": {"y": "series"}})js"), "e").plots.empty());
  const ReportSection section = report_section_of(
      json::parse(R"js({"metrics": {"y": "series"}, "report": {"plots": [{"metrics": ["y"]}]}})js"),
      "e");
  ASSERT_EQ(section.plots.size(), 1u);
  EXPECT_EQ(section.plots[0].metrics, std::vector<std::string>{"y"});
}

// A malformed stored section is an error naming where, never the generic plots.
TEST(ReportSection, AMalformedRegisteredSectionIsAnErrorNotTheGenericPlots) {
  const json document = json::parse(
      R"js({"metrics": {"y": "series"}, "report": {"plots": [{"metrics": ["y"], "x": 3}]}})js");
  try {
    report_section_of(document, "ledger entry 4 (claim \"c\")");
    FAIL() << "a malformed section was read";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "ledger entry 4 (claim \"c\"): $.report.plots[0].x: expected an object, found an "
              "integer");
  }
}

}  // namespace
}  // namespace proofline::report
