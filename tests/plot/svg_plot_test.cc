#include "src/plot/svg_plot.h"

#include <expat.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace proofline::plot {
namespace {

// What an XML parser (expat) sees in a document: each element with its
// attributes and the character data directly inside it.
struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
};

struct ParsedDocument {
  bool well_formed = false;
  std::string error;
  std::vector<Element> elements;
};

ParsedDocument parse_xml(const std::string& document) {
  struct State {
    ParsedDocument parsed;
    std::vector<std::size_t> open;
  } state;
  XML_Parser parser = XML_ParserCreate("UTF-8");
  XML_SetUserData(parser, &state);
  XML_SetElementHandler(
      parser,
      [](void* data, const XML_Char* name, const XML_Char** attributes) {
        auto* s = static_cast<State*>(data);
        Element element;
        element.name = name;
        for (int i = 0; attributes[i] != nullptr; i += 2) {
          element.attributes[attributes[i]] = attributes[i + 1];
        }
        s->open.push_back(s->parsed.elements.size());
        s->parsed.elements.push_back(std::move(element));
      },
      [](void* data, const XML_Char*) { static_cast<State*>(data)->open.pop_back(); });
  XML_SetCharacterDataHandler(parser, [](void* data, const XML_Char* text, int length) {
    auto* s = static_cast<State*>(data);
    if (!s->open.empty()) s->parsed.elements[s->open.back()].text.append(text, length);
  });
  state.parsed.well_formed =
      XML_Parse(parser, document.data(), static_cast<int>(document.size()), 1) == XML_STATUS_OK;
  if (!state.parsed.well_formed) state.parsed.error = XML_ErrorString(XML_GetErrorCode(parser));
  XML_ParserFree(parser);
  return state.parsed;
}

std::vector<const Element*> with_class(const ParsedDocument& doc, const std::string& cls) {
  std::vector<const Element*> found;
  for (const Element& e : doc.elements) {
    auto it = e.attributes.find("class");
    if (it != e.attributes.end() && it->second == cls) found.push_back(&e);
  }
  return found;
}

Figure sample_figure() {
  Figure figure;
  figure.title = "Fixed-bend leg";
  figure.x_axis = {"length scale α", ""};
  figure.y_axis = {"σ_min", "m/rad"};
  figure.series.push_back({"σ_min(J)", {1.0, 1.5, 2.0}, {0.03, 0.045, 0.06}});
  figure.series.push_back({"σ_min(Γ)", {1.0, 1.5, 2.0}, {0.022, 0.033, 0.044}, Marks::kMarkers});
  figure.reference_lines.push_back({0.025, "derate floor"});
  figure.bands.push_back({"spread", {1.0, 2.0}, {0.02, 0.02}, {0.03, 0.03}});
  return figure;
}

TEST(SvgPlot, RenderedDocumentIsWellFormedXmlWithAnSvgRoot) {
  const ParsedDocument doc = parse_xml(render_svg(sample_figure()));
  ASSERT_TRUE(doc.well_formed) << doc.error;
  ASSERT_FALSE(doc.elements.empty());
  EXPECT_EQ(doc.elements.front().name, "svg");
  EXPECT_EQ(doc.elements.front().attributes.at("xmlns"), "http://www.w3.org/2000/svg");
}

TEST(SvgPlot, TitleAndAxisLabelsWithUnitsAreTextElements) {
  const ParsedDocument doc = parse_xml(render_svg(sample_figure()));
  ASSERT_TRUE(doc.well_formed) << doc.error;
  ASSERT_EQ(with_class(doc, "title").size(), 1u);
  EXPECT_EQ(with_class(doc, "title")[0]->text, "Fixed-bend leg");
  EXPECT_EQ(with_class(doc, "x-label")[0]->text, "length scale α");
  EXPECT_EQ(with_class(doc, "y-label")[0]->text, "σ_min [m/rad]");
}

TEST(SvgPlot, LegendListsEverySeriesReferenceLineAndBand) {
  const ParsedDocument doc = parse_xml(render_svg(sample_figure()));
  ASSERT_TRUE(doc.well_formed) << doc.error;
  std::vector<std::string> entries;
  for (const Element* e : with_class(doc, "legend-entry")) entries.push_back(e->text);
  EXPECT_EQ(entries, (std::vector<std::string>{"σ_min(J)", "σ_min(Γ)", "derate floor", "spread"}));
}

TEST(SvgPlot, MarkupCharactersInTextAreEscapedAndRoundTrip) {
  Figure figure = sample_figure();
  figure.title = "a<b & c>d \"q\" 'p'";
  figure.series[0].label = "</text><script>";
  const std::string svg = render_svg(figure);
  EXPECT_EQ(svg.find("<script>"), std::string::npos);
  const ParsedDocument doc = parse_xml(svg);
  ASSERT_TRUE(doc.well_formed) << doc.error;
  EXPECT_EQ(with_class(doc, "title")[0]->text, figure.title);
  EXPECT_EQ(with_class(doc, "legend-entry")[0]->text, "</text><script>");
}

TEST(SvgPlot, EscapeXmlReplacesEachSpecialCharacter) {
  EXPECT_EQ(escape_xml("<&>\"'x"), "&lt;&amp;&gt;&quot;&apos;x");
}

TEST(SvgPlot, ReferenceLineSitsOnTheGridLineOfTheSameValue) {
  Figure figure;
  figure.series.push_back({"y", {0.0, 1.0}, {0.0, 1.0}});
  figure.reference_lines.push_back({0.4, "floor"});
  const ParsedDocument doc = parse_xml(render_svg(figure));
  ASSERT_TRUE(doc.well_formed) << doc.error;
  const auto refs = with_class(doc, "reference");
  ASSERT_EQ(refs.size(), 1u);
  // The y tick labelled "0.4" is drawn 4 px below its grid line (baseline offset).
  double tick_y = NAN;
  for (const Element* e : with_class(doc, "y-tick")) {
    if (e->text == "0.4") tick_y = std::stod(e->attributes.at("y")) - 4.0;
  }
  ASSERT_FALSE(std::isnan(tick_y));
  EXPECT_NEAR(std::stod(refs[0]->attributes.at("y1")), tick_y, 0.011);
}

TEST(SvgPlot, LogAxisSkipsNonPositivePointsAndBreaksTheLine) {
  Figure figure;
  figure.y_axis.log_scale = true;
  figure.series.push_back({"y", {1, 2, 3, 4, 5}, {1e-3, 1e-2, 0.0, 1e-1, 1.0}});
  const ParsedDocument doc = parse_xml(render_svg(figure));
  ASSERT_TRUE(doc.well_formed) << doc.error;
  EXPECT_EQ(with_class(doc, "series").size(), 2u);
  EXPECT_EQ(with_class(doc, "marker").size(), 4u);
  for (const Element* e : with_class(doc, "y-tick")) {
    const double v = std::stod(e->text);
    EXPECT_NEAR(std::log10(v), std::round(std::log10(v)), 1e-12) << e->text;
  }
}

bool is_nice_step(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (std::abs(mantissa - m) < 1e-9) return true;
  }
  return false;
}

TEST(SvgPlot, NiceTicksAreEvenlySpacedNiceMultiplesInsideTheRange) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> exponent(-6.0, 6.0), unit(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double scale = std::pow(10.0, exponent(rng));
    double lo = unit(rng) * scale, hi = unit(rng) * scale;
    if (lo > hi) std::swap(lo, hi);
    if (hi - lo < 1e-3 * scale) continue;
    const std::vector<double> ticks = nice_ticks(lo, hi, 6);
    ASSERT_GE(ticks.size(), 2u) << lo << " " << hi;
    ASSERT_LE(ticks.size(), 12u) << lo << " " << hi;
    const double step = ticks[1] - ticks[0];
    EXPECT_TRUE(is_nice_step(step)) << step;
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      EXPECT_GE(ticks[i], lo - 1e-9 * step);
      EXPECT_LE(ticks[i], hi + 1e-9 * step);
      EXPECT_NEAR(ticks[i] / step, std::round(ticks[i] / step), 1e-6);
      if (i > 0) {
        EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-9 * step);
      }
    }
  }
}

TEST(SvgPlot, MismatchedSeriesLengthsAreRejected) {
  Figure figure;
  figure.series.push_back({"y", {1.0, 2.0}, {1.0}});
  EXPECT_THROW(render_svg(figure), std::invalid_argument);
}

TEST(SvgPlot, NonPositiveLimitOnALogAxisIsRejected) {
  Figure figure = sample_figure();
  figure.y_axis.log_scale = true;
  figure.y_axis.min = 0.0;
  EXPECT_THROW(render_svg(figure), std::invalid_argument);
}

TEST(SvgPlot, WriteSvgWritesExactlyTheRenderedDocument) {
  const std::string path = ::testing::TempDir() + "/svg_plot_test.svg";
  const Figure figure = sample_figure();
  write_svg(path, figure);
  std::ifstream in(path);
  std::stringstream contents;
  contents << in.rdbuf();
  EXPECT_EQ(contents.str(), render_svg(figure));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace proofline::plot
