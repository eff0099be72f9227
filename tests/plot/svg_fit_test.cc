// Every text of a plot stays on the canvas, checked the way a reader's viewer
// draws it: librsvg renders the SVG with the installed DejaVu Sans, and the ink
// box of every <text> must lie inside the document. Also: twelve series get twelve
// different colours.
#include <gtest/gtest.h>
#include <librsvg/rsvg.h>

#include <memory>
#include <regex>
#include <set>
#include <string>

#include "src/plot/svg_plot.h"

namespace proofline::plot {
namespace {

struct Box {
  double x, y, width, height;
};

struct Rendered {
  double width = 0, height = 0;
  std::vector<std::pair<std::string, Box>> texts;  // id, ink box
};

Rendered render(const std::string& svg) {
  Rendered out;
  GError* error = nullptr;
  RsvgHandle* handle =
      rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg.data()), svg.size(), &error);
  EXPECT_NE(handle, nullptr) << (error ? error->message : "");
  if (!handle) return out;
  rsvg_handle_get_intrinsic_size_in_pixels(handle, &out.width, &out.height);
  const RsvgRectangle viewport{0, 0, out.width, out.height};
  for (int i = 0;; ++i) {
    const std::string id = "#t" + std::to_string(i);
    if (!rsvg_handle_has_sub(handle, id.c_str())) break;
    RsvgRectangle ink{}, logical{};
    if (rsvg_handle_get_geometry_for_layer(handle, id.c_str(), &viewport, &ink, &logical, &error)) {
      out.texts.emplace_back(id, Box{ink.x, ink.y, ink.width, ink.height});
    } else {
      ADD_FAILURE() << id << ": " << (error ? error->message : "no geometry");
      g_clear_error(&error);
    }
  }
  g_object_unref(handle);
  return out;
}

void expect_inside(const std::string& svg, const std::string& what) {
  const Rendered r = render(svg);
  ASSERT_GT(r.texts.size(), 3u) << what;
  for (const auto& [id, box] : r.texts) {
    EXPECT_GE(box.x, -0.5) << what << " " << id;
    EXPECT_GE(box.y, -0.5) << what << " " << id;
    EXPECT_LE(box.x + box.width, r.width + 0.5) << what << " " << id << " of " << r.width;
    EXPECT_LE(box.y + box.height, r.height + 0.5) << what << " " << id << " of " << r.height;
  }
}

std::vector<double> line(double slope) { return {slope, 2 * slope, 3 * slope}; }

Figure crowded(int series, const std::string& label_stem) {
  Figure figure;
  figure.title = "lengthening-never-helps: sigma_arm, sigma_gamma, standoff_sigma_gamma over α";
  figure.x_axis = {"length scale α of the upper arm and forearm", "1"};
  figure.y_axis = {"σ_min of J, J⊕ and Γ on the standoff leg", "m/rad"};
  for (int k = 0; k < series; ++k) {
    figure.series.emplace_back(label_stem + std::to_string(k), std::vector<double>{1, 1.5, 2},
                               line(0.01 * (k + 1)));
  }
  figure.reference_lines.push_back({0.025, "derate floor σ_min = 0.025"});
  figure.bands.emplace_back("spread across agents", std::vector<double>{1, 2},
                            std::vector<double>{0.01, 0.02}, std::vector<double>{0.03, 0.04});
  return figure;
}

TEST(SvgFit, LongLegendLabelsTitleAndAxisLabelsStayOnTheCanvas) {
  expect_inside(render_svg(crowded(3,
                                   "skeptics[0] skeptic-heavy-base cubic, base 50 kg: "
                                   "standoff_sigma_gamma ")),
                "long labels");
}

TEST(SvgFit, TwelveSeriesFitInHeightAndGetTwelveColours) {
  const std::string svg = render_svg(crowded(12, "rebuilds[0] rebuild-mujoco: sigma "));
  expect_inside(svg, "twelve series");
  std::set<std::string> colours;
  const std::regex polyline("class=\"series\"[^>]*stroke=\"(#[0-9a-f]{6})\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), polyline);
       it != std::sregex_iterator(); ++it) {
    colours.insert((*it)[1]);
  }
  EXPECT_EQ(colours.size(), 12u);
}

TEST(SvgFit, ASmallFigureWithAVeryLongTitleIsCutToFit) {
  Figure figure = crowded(2, "a label that is far too long for a figure this small, honestly ");
  figure.width = 300;
  figure.height = 150;
  figure.title = std::string(200, 'W');
  expect_inside(render_svg(figure), "small figure");
}

TEST(SvgFit, TextWidthIsNeverBelowWhatLibrsvgDraws) {
  for (const std::string text :
       {"WWWW mmmm", "rebuilds[0] rebuild-linear", "σ_min(J⊕) α θ3", "0.000125 1e-05 (+0.83)"}) {
    Figure figure;
    figure.title = text;
    figure.series.emplace_back("s", std::vector<double>{0, 1}, std::vector<double>{0, 1});
    const Rendered r = render(render_svg(figure));
    ASSERT_FALSE(r.texts.empty());
    // t0 is the title, set at 15 px unless it had to shrink.
    EXPECT_LE(r.texts[0].second.width, text_width(text, 15) + 1.0) << text;
  }
}

}  // namespace
}  // namespace proofline::plot
