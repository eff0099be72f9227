// Which series share a figure and how its axes are labelled: generic without a
// "report" section (nothing about the domain assumed), as declared with one.
#include "src/report/report_figures.h"

#include <gtest/gtest.h>

#include <set>

#include "tests/support/report_fixture.h"

namespace proofline::report {
namespace {

using nlohmann::json;

ClaimStatus sample_status() { return sample_input("c", "T", "S").statuses[0]; }

ReportSection section_of(const std::string& text) {
  return read_report_section(JsonReader(json::parse(text), "c.json", JsonPath().key("report")),
                             {{"sigma_arm", rules::MetricKind::kSeries},
                              {"sigma_gamma", rules::MetricKind::kSeries},
                              {"gamma_over_arm", rules::MetricKind::kSeries}});
}

const NamedFigure* find_figure(const std::vector<NamedFigure>& figures, const std::string& file) {
  for (const NamedFigure& figure : figures) {
    if (figure.file == file) return &figure;
  }
  return nullptr;
}

TEST(ReportFigures, WithoutASectionEachSeriesIsAloneWithTheAgentsXNameAndNoUnit) {
  const std::vector<NamedFigure> figures = figures_for(sample_status(), ReportSection{});
  std::set<std::string> files;
  for (const NamedFigure& figure : figures) files.insert(figure.file);
  EXPECT_EQ(files, (std::set<std::string>{"c--gamma_over_arm.svg", "c--sigma_arm.svg",
                                          "c--sigma_gamma.svg"}));
  for (const NamedFigure& named : figures) {
    EXPECT_EQ(named.figure.x_axis.label, "alpha") << named.file;
    EXPECT_EQ(named.figure.x_axis.unit, "") << named.file;
    EXPECT_EQ(named.figure.y_axis.unit, "") << named.file;
    EXPECT_EQ(named.figure.series.size(), 2u) << named.file;  // the two rebuilds
  }
  EXPECT_EQ(find_figure(figures, "c--sigma_arm.svg")->figure.y_axis.label, "sigma_arm");
}

TEST(ReportFigures, OnlyTheClaimsDeclaredSeriesAreDrawn) {
  // The agents also report gamma_over_arm, which this claim does not declare.
  const std::vector<NamedFigure> figures =
      figures_for(sample_status(), ReportSection{},
                  {{"sigma_arm", rules::MetricKind::kSeries}, {"k", rules::MetricKind::kScalar}});
  ASSERT_EQ(figures.size(), 1u);
  EXPECT_EQ(figures[0].file, "c--sigma_arm.svg");
}

TEST(ReportFigures, ADeclaredPlotDrawsItsMetricsTogetherWithItsLabelsAndUnits) {
  const std::vector<NamedFigure> figures = figures_for(
      sample_status(),
      section_of(R"js({"plots": [{"metrics": ["sigma_arm", "sigma_gamma"], "title": "σ_min",
                   "x": {"param": "alpha", "label": "arm length scale α", "unit": "1"},
                   "y": {"label": "σ_min", "unit": "m/s per rad/s", "log": false},
                   "legend": {"sigma_arm": "σ_min(J)", "sigma_gamma": "σ_min(Γ)"
}
}]
})js"));
  const NamedFigure* together = find_figure(figures, "c--sigma_arm-sigma_gamma.svg");
  ASSERT_NE(together, nullptr);
  EXPECT_EQ(figures.size(), 2u);  // and gamma_over_arm alone
  EXPECT_EQ(together->figure.title, "c: σ_min");
  EXPECT_EQ(together->figure.x_axis.label, "arm length scale α");
  EXPECT_EQ(together->figure.x_axis.unit, "1");
  EXPECT_EQ(together->figure.y_axis.unit, "m/s per rad/s");
  EXPECT_FALSE(together->figure.y_axis.log_scale);
  ASSERT_EQ(together->figure.series.size(), 4u);  // 2 rebuilds × 2 metrics, declared order
  EXPECT_EQ(together->figure.series[0].label, "rebuild-0: σ_min(J)");
  EXPECT_EQ(together->figure.series[3].label, "rebuild-1: σ_min(Γ)");
}

TEST(ReportFigures, VariantsOfADeclaredPlotGetOneFigurePerMetric) {
  ClaimStatus status = sample_status();
  for (claims::VariantRecord& variant : status.jobs[2].verdict->record.variants) {
    variant.metrics = {{"sigma_arm", alpha_series({1, 2}, {0.03, 0.06})},
                       {"sigma_gamma", alpha_series({1, 2}, {0.02, 0.04})}};
  }
  const std::vector<NamedFigure> figures = figures_for(
      status, section_of(R"js({"plots": [{"metrics": ["sigma_arm", "sigma_gamma"], "title": "σ",
                   "legend": {"sigma_arm": "σ_min(J)"}}]})js"));
  const NamedFigure* arm =
      find_figure(figures, "c--sigma_arm-sigma_gamma--sigma_arm--skeptics_0_.svg");
  const NamedFigure* gamma =
      find_figure(figures, "c--sigma_arm-sigma_gamma--sigma_gamma--skeptics_0_.svg");
  ASSERT_NE(arm, nullptr);
  ASSERT_NE(gamma, nullptr);
  EXPECT_EQ(arm->figure.title, "c: σ, σ_min(J) (skeptics[0] variants)");
  // Two variants with one label: the legend tells them apart, and names no metric.
  ASSERT_EQ(arm->figure.series.size(), 2u);
  EXPECT_EQ(arm->figure.series[0].label, "cubic, base 50 kg");
  EXPECT_EQ(arm->figure.series[1].label, "cubic, base 50 kg (2)");
}

TEST(ReportFigures, ADeclaredLabelIsNeverPutOnAnotherX) {
  ClaimStatus status = sample_status();
  // The second rebuild reports sigma_arm over theta3 instead.
  status.jobs[1].verdict->record.metrics["sigma_arm"]["x_name"] = "theta3";
  const std::vector<NamedFigure> figures =
      figures_for(status, section_of(R"js({"plots": [{"metrics": ["sigma_arm"],
                            "x": {"param": "alpha", "label": "arm length scale α"}}]})js"));
  int labelled = 0, generic = 0;
  for (const NamedFigure& named : figures) {
    if (named.figure.x_axis.label == "arm length scale α") {
      ++labelled;
      EXPECT_EQ(named.figure.series.size(), 1u);
    }
    if (named.figure.x_axis.label == "theta3") ++generic;
  }
  EXPECT_EQ(labelled, 1);
  EXPECT_EQ(generic, 1);
}

TEST(ReportFigures, GroupByGivesOneFigurePerValueOfTheParam) {
  ClaimStatus status = sample_status();
  status.jobs[1].verdict->record.params["mass_law"] = "cubic";
  const std::vector<NamedFigure> figures = figures_for(
      status, section_of(R"js({"plots": [{"metrics": ["sigma_arm"], "group_by": "mass_law"}]})js"));
  const NamedFigure* linear = find_figure(figures, "c--sigma_arm--mass_law_linear.svg");
  const NamedFigure* cubic = find_figure(figures, "c--sigma_arm--mass_law_cubic.svg");
  ASSERT_NE(linear, nullptr);
  ASSERT_NE(cubic, nullptr);
  EXPECT_EQ(linear->figure.series.size(), 1u);
  EXPECT_EQ(cubic->figure.title, "c: sigma_arm (mass_law = cubic)");
}

}  // namespace
}  // namespace proofline::report
