// The plots of CLAIMS.md: skeptic variants are plotted, no legend shows a label
// twice, and every text of every plot lies on its canvas as librsvg draws it.
#include <gtest/gtest.h>
#include <librsvg/rsvg.h>

#include <regex>
#include <set>

#include "src/report/claims_report.h"
#include "tests/support/report_fixture.h"

namespace proofline::report {
namespace {

// Two variants with the same label, each reporting the σ series.
ReportInput with_variant_series() {
  ReportInput input = sample_input("c", "T", "S");
  JobStatus& skeptic = input.statuses[0].jobs[2];
  for (claims::VariantRecord& variant : skeptic.verdict->record.variants) {
    variant.metrics = {{"sigma_arm", alpha_series({1, 1.5, 2}, {0.031, 0.047, 0.061})},
                       {"gamma_over_arm", alpha_series({1, 1.5, 2}, {0.71, 0.7, 0.69})}};
  }
  return input;
}

std::vector<std::string> legend_labels(const std::string& svg) {
  std::vector<std::string> labels;
  const std::regex entry("class=\"legend-entry\"[^>]*>([^<]*)<");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), entry); it != std::sregex_iterator();
       ++it) {
    labels.push_back((*it)[1]);
  }
  return labels;
}

TEST(ReportPlots, SkepticVariantsArePlottedWithDistinctLegendLabels) {
  const RenderedReport report = render_claims_report(with_variant_series());
  ASSERT_FALSE(report.plots.empty());
  bool variant_plotted = false;
  for (const auto& [path, svg] : report.plots) {
    const std::vector<std::string> labels = legend_labels(svg);
    const std::set<std::string> distinct(labels.begin(), labels.end());
    EXPECT_EQ(distinct.size(), labels.size()) << path;
    if (path.find("--skeptics_0_") != std::string::npos) {  // a figure of its variants
      variant_plotted = true;
      for (const std::string& label : labels) {
        if (label == "spread across variants") continue;
        EXPECT_NE(label.find("cubic, base 50 kg"), std::string::npos) << path << ": " << label;
      }
    }
  }
  EXPECT_TRUE(variant_plotted);
}

TEST(ReportPlots, EveryTextOfEveryPlotLiesOnItsCanvas) {
  const RenderedReport report = render_claims_report(with_variant_series());
  for (const auto& [path, svg] : report.plots) {
    GError* error = nullptr;
    RsvgHandle* handle =
        rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg.data()), svg.size(), &error);
    ASSERT_NE(handle, nullptr) << path;
    double width = 0, height = 0;
    rsvg_handle_get_intrinsic_size_in_pixels(handle, &width, &height);
    const RsvgRectangle viewport{0, 0, width, height};
    int texts = 0;
    for (int i = 0;; ++i) {
      const std::string id = "#t" + std::to_string(i);
      if (!rsvg_handle_has_sub(handle, id.c_str())) break;
      RsvgRectangle ink{}, logical{};
      ASSERT_TRUE(rsvg_handle_get_geometry_for_layer(handle, id.c_str(), &viewport, &ink, &logical,
                                                     &error));
      EXPECT_GE(ink.x, -0.5) << path << id;
      EXPECT_GE(ink.y, -0.5) << path << id;
      EXPECT_LE(ink.x + ink.width, width + 0.5) << path << id;
      EXPECT_LE(ink.y + ink.height, height + 0.5) << path << id;
      ++texts;
    }
    EXPECT_GT(texts, 5) << path;
    g_object_unref(handle);
  }
}

}  // namespace
}  // namespace proofline::report
