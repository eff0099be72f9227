#pragma once
// A small SVG plotting library: line and marker plots of a few series against one
// x axis, for studies and for CLAIMS.md. A Figure is plain data; render_svg turns
// it into a standalone SVG document and write_svg writes that document whole or
// not at all.
//
//   proofline::plot::Figure figure;
//   figure.title = "Fixed-bend leg";
//   figure.x_axis = {"length scale α", "1"};
//   figure.y_axis = {"σ_min", "m/rad", /*log_scale=*/true};
//   figure.series.push_back({"σ_min(J)", alpha, sigma_arm});
//   figure.reference_lines.push_back({0.025, "derate floor"});
//   proofline::plot::write_svg("fixed_bend.svg", figure);

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace proofline::plot {

/// How a series is drawn.
enum class Marks { kLine, kMarkers, kLineAndMarkers };

/// One curve: y[i] against x[i]. Non-finite points (and, on a log axis, y <= 0)
/// are skipped and break the line there. `color` is any SVG colour; empty picks
/// the next colour of the built-in palette.
struct Series {
  Series() = default;
  Series(std::string label_, std::vector<double> x_, std::vector<double> y_,
         Marks marks_ = Marks::kLineAndMarkers, std::string color_ = {})
      : label(std::move(label_)),
        x(std::move(x_)),
        y(std::move(y_)),
        marks(marks_),
        color(std::move(color_)) {}

  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  Marks marks = Marks::kLineAndMarkers;
  std::string color;
};

/// A horizontal line across the whole plot at `y` (e.g. a σ floor), labelled at
/// its right end and listed in the legend.
struct ReferenceLine {
  ReferenceLine() = default;
  ReferenceLine(double y_, std::string label_, std::string color_ = "#555555")
      : y(y_), label(std::move(label_)), color(std::move(color_)) {}

  double y = 0.0;
  std::string label;
  std::string color = "#555555";
};

/// A shaded region between two curves sampled at the same x (a spread, a
/// tolerance). For a horizontal band give two x values and constant bounds.
struct Band {
  Band() = default;
  Band(std::string label_, std::vector<double> x_, std::vector<double> y_low_,
       std::vector<double> y_high_)
      : label(std::move(label_)),
        x(std::move(x_)),
        y_low(std::move(y_low_)),
        y_high(std::move(y_high_)) {}

  std::string label;
  std::vector<double> x;
  std::vector<double> y_low;
  std::vector<double> y_high;
  std::string color = "#1f77b4";
  double opacity = 0.18;
};

/// An axis is drawn as "label [unit]"; an empty unit drops the brackets. Limits
/// left empty are taken from the data (with a margin, rounded to ticks).
struct Axis {
  Axis() = default;
  Axis(std::string label_, std::string unit_, bool log_scale_ = false)
      : label(std::move(label_)), unit(std::move(unit_)), log_scale(log_scale_) {}

  std::string label;
  std::string unit;
  bool log_scale = false;
  std::optional<double> min;
  std::optional<double> max;
};

struct Figure {
  std::string title;
  Axis x_axis;
  Axis y_axis;
  std::vector<Series> series;
  std::vector<ReferenceLine> reference_lines;
  std::vector<Band> bands;
  int width = 720;   ///< pixels
  int height = 450;  ///< pixels
};

/// The SVG document for `figure` (UTF-8, with an XML declaration). Every text is
/// escaped for XML, has an id "t0", "t1", ... and fits the canvas: the legend is as
/// wide as its longest label (the canvas grows for it, up to a limit past which
/// labels are cut with "…"), the canvas is as tall as the legend, and a title or
/// axis label too long is set smaller, then cut. Text is measured with DejaVu Sans,
/// the first font the document names.
/// \throws std::invalid_argument if a series' x and y (or a band's arrays) differ
///         in length, if the size is below 200×150 px, or if an explicit axis limit
///         is not finite, not increasing, or not positive on a log axis.
std::string render_svg(const Figure& figure);

/// Renders `figure` and writes it to `path` with write_file_atomically.
/// \throws InputError naming `path` if it cannot be written.
void write_svg(const std::string& path, const Figure& figure);

/// Tick positions at "nice" numbers (1, 2, 2.5 or 5 × 10^k) covering [lo, hi],
/// about `target_count` of them, every tick inside [lo, hi] (up to rounding).
/// Precondition: lo < hi, both finite, target_count >= 2.
std::vector<double> nice_ticks(double lo, double hi, int target_count = 6);

/// Ticks for a log axis over [lo, hi] (0 < lo < hi): the powers of ten inside,
/// or, when fewer than two fit, nice linear ticks.
std::vector<double> log_ticks(double lo, double hi);

/// The advance width in pixels of `text` (UTF-8) set in DejaVu Sans at `font_size`
/// px; characters outside ASCII count as wide ones, so it errs on the wide side.
double text_width(std::string_view text, double font_size);

/// `text`, cut at the end with "…" so that text_width(result) <= `width` (whole
/// characters only; "…" alone when nothing else fits).
std::string fit_text(const std::string& text, double font_size, double width);

/// `text` with its control and bidi characters made visible (src/common/terminal_text.h)
/// and &, <, >, " and ' replaced by XML entities: always well-formed XML character data.
std::string escape_xml(std::string_view text);

}  // namespace proofline::plot
