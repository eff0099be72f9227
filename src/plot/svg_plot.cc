#include "src/plot/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "src/common/atomic_file.h"
#include "src/common/terminal_text.h"

namespace proofline::plot {
namespace {

// Twelve colours told apart by hue and lightness (Tableau 10 and two dark tones).
constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                    "#9467bd", "#8c564b", "#e377c2", "#17becf",
                                    "#7f7f7f", "#bcbd22", "#393b79", "#000000"};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

// Plot-area margins in pixels; the legend sits in the right margin.
constexpr double kMarginLeft = 78.0;
constexpr double kMarginTop = 42.0;
constexpr double kMarginBottom = 56.0;
constexpr double kLegendWidth = 190.0;

// Advance widths of DejaVu Sans (the font the SVG asks for first) in 1/2048 em,
// for ASCII 32..126; text is laid out with them so that it fits the canvas.
constexpr int kDejaVuAdvance[95] = {
    651,  821,  942,  1716, 1303, 1946, 1597, 563,  799,  799,  1024, 1716, 651,  739,  651,  690,
    1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 690,  690,  1716, 1716, 1716, 1087,
    2048, 1401, 1405, 1430, 1577, 1294, 1178, 1587, 1540, 604,  604,  1343, 1141, 1767, 1532, 1612,
    1235, 1612, 1423, 1300, 1251, 1499, 1401, 2025, 1403, 1251, 1403, 799,  690,  799,  1716, 1024,
    1024, 1255, 1300, 1126, 1300, 1260, 721,  1300, 1298, 569,  569,  1186, 569,  1995, 1298, 1253,
    1300, 1300, 842,  1067, 803,  1298, 1212, 1675, 1212, 1212, 1075, 1303, 690,  1303, 1716};
// Any other character (α, σ, ⊕, …): as wide as the widest common glyphs.
constexpr int kOtherAdvance = 1716;

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", value);
  return buffer;
}

// Pixel sizes are whole numbers unless the layout made them otherwise.
std::string number_or_int(double value) {
  if (value == std::floor(value)) return std::to_string(static_cast<long long>(value));
  return number(value);
}

std::string tick_label(double value, double step) {
  if (std::abs(value) < std::abs(step) * 1e-9) value = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string axis_title(const Axis& axis) {
  if (axis.unit.empty()) return axis.label;
  return axis.label + " [" + axis.unit + "]";
}

bool usable(double value, bool log_scale) {
  return std::isfinite(value) && (!log_scale || value > 0.0);
}

void check_limit(const std::optional<double>& limit, bool log_scale, const char* what) {
  if (!limit) return;
  if (!std::isfinite(*limit) || (log_scale && *limit <= 0.0)) {
    throw std::invalid_argument(std::string("expected a finite") +
                                (log_scale ? " positive " : " ") + what + ", got " +
                                std::to_string(*limit));
  }
}

// The drawn interval of one axis: data extent widened to whole ticks.
struct Range {
  double lo = 0.0;
  double hi = 1.0;
  std::vector<double> ticks;
};

Range make_range(const Axis& axis, double data_lo, double data_hi) {
  check_limit(axis.min, axis.log_scale, "axis minimum");
  check_limit(axis.max, axis.log_scale, "axis maximum");
  if (axis.min && axis.max && !(*axis.min < *axis.max)) {
    throw std::invalid_argument("expected axis minimum < maximum, got " +
                                std::to_string(*axis.min) + " and " + std::to_string(*axis.max));
  }
  if (!(data_lo <= data_hi)) {  // no data at all
    data_lo = axis.log_scale ? 1.0 : 0.0;
    data_hi = axis.log_scale ? 10.0 : 1.0;
  }
  double lo = axis.min.value_or(data_lo);
  double hi = axis.max.value_or(data_hi);
  if (!(lo < hi)) {
    const double pad = axis.log_scale ? 0.0 : (lo == 0.0 ? 1.0 : 0.1 * std::abs(lo));
    if (axis.log_scale) {
      lo /= 2.0;
      hi *= 2.0;
    } else {
      lo -= pad;
      hi += pad;
    }
  }
  Range range;
  if (axis.log_scale) {
    if (!axis.min) lo = std::pow(10.0, std::floor(std::log10(lo) + 1e-12));
    if (!axis.max) hi = std::pow(10.0, std::ceil(std::log10(hi) - 1e-12));
    if (!(lo < hi)) hi = lo * 10.0;
    range.lo = lo;
    range.hi = hi;
    range.ticks = log_ticks(lo, hi);
    return range;
  }
  std::vector<double> ticks = nice_ticks(lo, hi);
  const double step = ticks.size() >= 2 ? ticks[1] - ticks[0] : hi - lo;
  if (!axis.min) lo = std::floor(lo / step + 1e-9) * step;
  if (!axis.max) hi = std::ceil(hi / step - 1e-9) * step;
  range.lo = lo;
  range.hi = hi;
  range.ticks = nice_ticks(lo, hi);
  return range;
}

class Canvas {
 public:
  Canvas(const Figure& figure, Range x, Range y, double width, double height, double legend_width)
      : x_(std::move(x)),
        y_(std::move(y)),
        x_log_(figure.x_axis.log_scale),
        y_log_(figure.y_axis.log_scale),
        left_(kMarginLeft),
        top_(kMarginTop),
        right_(width - legend_width),
        bottom_(height - kMarginBottom) {}

  double px(double x) const { return left_ + fraction(x, x_, x_log_) * (right_ - left_); }
  double py(double y) const { return bottom_ - fraction(y, y_, y_log_) * (bottom_ - top_); }
  bool inside_y(double y) const {
    return fraction(y, y_, y_log_) >= -1e-9 && fraction(y, y_, y_log_) <= 1.0 + 1e-9;
  }

  double left() const { return left_; }
  double right() const { return right_; }
  double top() const { return top_; }
  double bottom() const { return bottom_; }
  const Range& x_range() const { return x_; }
  const Range& y_range() const { return y_; }

 private:
  static double fraction(double v, const Range& r, bool log_scale) {
    if (log_scale)
      return (std::log10(v) - std::log10(r.lo)) / (std::log10(r.hi) - std::log10(r.lo));
    return (v - r.lo) / (r.hi - r.lo);
  }

  Range x_, y_;
  bool x_log_, y_log_;
  double left_, top_, right_, bottom_;
};

void extend(double v, double* lo, double* hi) {
  *lo = std::min(*lo, v);
  *hi = std::max(*hi, v);
}

// Polyline pieces of the usable points, split wherever a point is unusable.
std::vector<std::string> polyline_pieces(const Canvas& canvas, const std::vector<double>& x,
                                         const std::vector<double>& y, bool x_log, bool y_log) {
  std::vector<std::string> pieces;
  std::string current;
  int count = 0;
  auto flush = [&] {
    if (count >= 2) pieces.push_back(current);
    current.clear();
    count = 0;
  };
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!usable(x[i], x_log) || !usable(y[i], y_log)) {
      flush();
      continue;
    }
    if (count > 0) current += ' ';
    current += number(canvas.px(x[i])) + "," + number(canvas.py(y[i]));
    ++count;
  }
  flush();
  return pieces;
}

}  // namespace

double text_width(std::string_view text, double font_size) {
  double units = 0.0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80 && c < 0xC0) continue;  // a UTF-8 continuation byte
    units += (c >= 32 && c <= 126) ? kDejaVuAdvance[c - 32] : kOtherAdvance;
  }
  return units / 2048.0 * font_size;
}

std::string fit_text(const std::string& text, double font_size, double width) {
  if (text_width(text, font_size) <= width) return text;
  const std::string ellipsis = "…";
  std::string cut = text;
  while (!cut.empty() && text_width(cut + ellipsis, font_size) > width) {
    cut.pop_back();
    while (!cut.empty() && (static_cast<unsigned char>(cut.back()) & 0xC0) == 0x80) cut.pop_back();
    if (!cut.empty() && static_cast<unsigned char>(cut.back()) >= 0xC0) cut.pop_back();
  }
  return cut + ellipsis;
}

namespace {

// Series k's dash pattern and marker shape: curves that coincide (rebuilds that
// agree) stay distinguishable, in colour and without it.
std::string dash_attribute(std::size_t k) {
  static const char* const kDashes[] = {"", "8 4", "2 3", "10 3 2 3", "5 5", "1 5"};
  const char* dash = kDashes[k % (sizeof kDashes / sizeof kDashes[0])];
  return *dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : std::string();
}

std::string marker_shape(std::size_t k, double x, double y, const std::string& color,
                         const char* css_class = "marker") {
  const std::string cls = std::string("class=\"") + css_class + "\" ";
  switch (k % 5) {
    case 0:
      return "<circle " + cls + "cx=\"" + number(x) + "\" cy=\"" + number(y) +
             "\" r=\"3.5\" fill=\"" + color + "\"/>";
    case 1:
      return "<rect " + cls + "x=\"" + number(x - 3.5) + "\" y=\"" + number(y - 3.5) +
             "\" width=\"7\" height=\"7\" fill=\"none\" stroke=\"" + color +
             "\" stroke-width=\"1.5\"/>";
    case 2:
      return "<path " + cls + "d=\"M" + number(x) + " " + number(y - 4.5) + "L" + number(x + 4) +
             " " + number(y + 3) + "L" + number(x - 4) + " " + number(y + 3) + "Z\" fill=\"" +
             color + "\"/>";
    case 3:
      return "<path " + cls + "d=\"M" + number(x) + " " + number(y - 4.5) + "L" + number(x + 4.5) +
             " " + number(y) + "L" + number(x) + " " + number(y + 4.5) + "L" + number(x - 4.5) +
             " " + number(y) + "Z\" fill=\"none\" stroke=\"" + color + "\" stroke-width=\"1.5\"/>";
    default:
      return "<path " + cls + "d=\"M" + number(x - 4) + " " + number(y - 4) + "L" + number(x + 4) +
             " " + number(y + 4) + "M" + number(x - 4) + " " + number(y + 4) + "L" + number(x + 4) +
             " " + number(y - 4) + "\" stroke=\"" + color + "\" stroke-width=\"1.5\"/>";
  }
}

}  // namespace

std::string escape_xml(std::string_view raw) {
  // XML 1.0 cannot hold most control characters even as references; they, and the
  // bidi controls, are shown as visible escapes (src/common/terminal_text.h).
  const std::string text = visible_text(raw, Lines::kKeep);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<double> nice_ticks(double lo, double hi, int target_count) {
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi) || target_count < 2) {
    throw std::invalid_argument("nice_ticks: expected finite lo < hi and target_count >= 2, got [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "], " +
                                std::to_string(target_count));
  }
  const double raw = (hi - lo) / (target_count - 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * magnitude;
  for (double multiple : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (multiple * magnitude >= raw) {
      step = multiple * magnitude;
      break;
    }
  }
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first;; k += 1.0) {
    const double tick = k * step;
    if (tick > hi + step * 1e-9) break;
    ticks.push_back(std::abs(tick) < step * 1e-9 ? 0.0 : tick);
  }
  return ticks;
}

std::vector<double> log_ticks(double lo, double hi) {
  if (!(lo > 0.0 && lo < hi && std::isfinite(hi))) {
    throw std::invalid_argument("log_ticks: expected 0 < lo < hi, got [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
  }
  std::vector<double> ticks;
  for (double e = std::ceil(std::log10(lo) - 1e-9); e <= std::log10(hi) + 1e-9; e += 1.0) {
    ticks.push_back(std::pow(10.0, e));
  }
  if (ticks.size() >= 2) return ticks;
  return nice_ticks(lo, hi);
}

std::string render_svg(const Figure& figure) {
  if (figure.width < 200 + static_cast<int>(kLegendWidth) / 2 || figure.height < 150) {
    throw std::invalid_argument("expected a figure of at least 295x150 px, got " +
                                std::to_string(figure.width) + "x" + std::to_string(figure.height));
  }
  const bool x_log = figure.x_axis.log_scale;
  const bool y_log = figure.y_axis.log_scale;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  for (const Series& s : figure.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument(
          "series '" + s.label + "': expected x and y of equal length, got " +
          std::to_string(s.x.size()) + " and " + std::to_string(s.y.size()));
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s.x[i], x_log) || !usable(s.y[i], y_log)) continue;
      extend(s.x[i], &x_lo, &x_hi);
      extend(s.y[i], &y_lo, &y_hi);
    }
  }
  for (const Band& b : figure.bands) {
    if (b.x.size() != b.y_low.size() || b.x.size() != b.y_high.size()) {
      throw std::invalid_argument("band '" + b.label +
                                  "': expected x, y_low and y_high of equal length");
    }
    for (std::size_t i = 0; i < b.x.size(); ++i) {
      if (!usable(b.x[i], x_log)) continue;
      extend(b.x[i], &x_lo, &x_hi);
      if (usable(b.y_low[i], y_log)) extend(b.y_low[i], &y_lo, &y_hi);
      if (usable(b.y_high[i], y_log)) extend(b.y_high[i], &y_lo, &y_hi);
    }
  }
  for (const ReferenceLine& r : figure.reference_lines) {
    if (usable(r.y, y_log)) extend(r.y, &y_lo, &y_hi);
  }
  // Layout: the legend is as wide as its longest entry (the canvas grows to keep
  // the plot area at least kMinPlotWidth wide) and as tall as its rows; every
  // other text is cut with "…" where it would leave the canvas.
  double longest = 0.0;
  std::size_t rows = figure.series.size() + figure.reference_lines.size() + figure.bands.size();
  for (const Series& s : figure.series) longest = std::max(longest, text_width(s.label, 12));
  for (const ReferenceLine& r : figure.reference_lines) {
    longest = std::max(longest, text_width(r.label, 12));
  }
  for (const Band& b : figure.bands) longest = std::max(longest, text_width(b.label, 12));
  constexpr double kMinPlotWidth = 360.0;
  constexpr double kMaxLegendWidth = 420.0;
  const double legend_width =
      std::min(kMaxLegendWidth, std::max(kLegendWidth, 14.0 + 30.0 + longest + 10.0));
  const double plot_width =
      std::min(kMinPlotWidth, figure.width - kMarginLeft - kLegendWidth);  // never narrower
  const double width = std::max<double>(figure.width, kMarginLeft + plot_width + legend_width);
  const double height =
      std::max<double>(figure.height, kMarginTop + 8.0 + 20.0 * rows + kMarginBottom);
  const double legend_text_width = legend_width - 14.0 - 30.0 - 6.0;
  const Canvas canvas(figure, make_range(figure.x_axis, x_lo, x_hi),
                      make_range(figure.y_axis, y_lo, y_hi), width, height, legend_width);
  double title_size = 15.0;
  while (title_size > 11.0 && text_width(figure.title, title_size) > width - 16.0) {
    title_size -= 1.0;
  }
  const std::string title = fit_text(figure.title, title_size, width - 16.0);
  const double title_x =
      std::clamp((canvas.left() + canvas.right()) / 2, 8.0 + text_width(title, title_size) / 2,
                 width - 8.0 - text_width(title, title_size) / 2);

  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << number_or_int(width)
      << "\" height=\"" << number_or_int(height) << "\" viewBox=\"0 0 " << number_or_int(width)
      << ' ' << number_or_int(height)
      << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text class=\"title\" x=\"" << number(title_x)
      << "\" y=\"24\" text-anchor=\"middle\" font-size=\"" << title_size << "\">"
      << escape_xml(title) << "</text>\n";

  // grid and ticks
  const double x_step = canvas.x_range().ticks.size() >= 2
                            ? canvas.x_range().ticks[1] - canvas.x_range().ticks[0]
                            : 1.0;
  const double y_step = canvas.y_range().ticks.size() >= 2
                            ? canvas.y_range().ticks[1] - canvas.y_range().ticks[0]
                            : 1.0;
  svg << "<g class=\"grid\" stroke=\"#e0e0e0\" stroke-width=\"1\">\n";
  for (double t : canvas.x_range().ticks) {
    svg << "<line x1=\"" << number(canvas.px(t)) << "\" y1=\"" << number(canvas.top()) << "\" x2=\""
        << number(canvas.px(t)) << "\" y2=\"" << number(canvas.bottom()) << "\"/>\n";
  }
  for (double t : canvas.y_range().ticks) {
    svg << "<line x1=\"" << number(canvas.left()) << "\" y1=\"" << number(canvas.py(t))
        << "\" x2=\"" << number(canvas.right()) << "\" y2=\"" << number(canvas.py(t)) << "\"/>\n";
  }
  svg << "</g>\n<g class=\"ticks\" fill=\"#222222\">\n";
  for (double t : canvas.x_range().ticks) {
    svg << "<text class=\"x-tick\" x=\"" << number(canvas.px(t)) << "\" y=\""
        << number(canvas.bottom() + 16) << "\" text-anchor=\"middle\">"
        << escape_xml(tick_label(t, x_step)) << "</text>\n";
  }
  for (double t : canvas.y_range().ticks) {
    svg << "<text class=\"y-tick\" x=\"" << number(canvas.left() - 6) << "\" y=\""
        << number(canvas.py(t) + 4) << "\" text-anchor=\"end\">"
        << escape_xml(tick_label(t, y_log ? t : y_step)) << "</text>\n";
  }
  svg << "</g>\n";
  svg << "<rect class=\"frame\" x=\"" << number(canvas.left()) << "\" y=\"" << number(canvas.top())
      << "\" width=\"" << number(canvas.right() - canvas.left()) << "\" height=\""
      << number(canvas.bottom() - canvas.top()) << "\" fill=\"none\" stroke=\"#222222\"/>\n";
  svg << "<text class=\"x-label\" x=\"" << number((canvas.left() + canvas.right()) / 2) << "\" y=\""
      << number(height - 14.0) << "\" text-anchor=\"middle\">"
      << escape_xml(fit_text(axis_title(figure.x_axis), 12, canvas.right() - canvas.left()))
      << "</text>\n";
  const double y_mid = (canvas.top() + canvas.bottom()) / 2;
  svg << "<text class=\"y-label\" x=\"18\" y=\"" << number(y_mid)
      << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " << number(y_mid) << ")\">"
      << escape_xml(fit_text(axis_title(figure.y_axis), 12, height - 16.0)) << "</text>\n";

  // data, clipped to the plot area
  svg << "<defs><clipPath id=\"plot-area\"><rect x=\"" << number(canvas.left()) << "\" y=\""
      << number(canvas.top()) << "\" width=\"" << number(canvas.right() - canvas.left())
      << "\" height=\"" << number(canvas.bottom() - canvas.top())
      << "\"/></clipPath></defs>\n<g clip-path=\"url(#plot-area)\">\n";
  for (const Band& b : figure.bands) {
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < b.x.size(); ++i) {
      if (usable(b.x[i], x_log) && usable(b.y_high[i], y_log) && usable(b.y_low[i], y_log)) {
        xs.push_back(b.x[i]);
        ys.push_back(b.y_high[i]);
      }
    }
    std::string points;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      points += number(canvas.px(xs[i])) + "," + number(canvas.py(ys[i])) + " ";
    }
    for (std::size_t i = b.x.size(); i-- > 0;) {
      if (usable(b.x[i], x_log) && usable(b.y_high[i], y_log) && usable(b.y_low[i], y_log)) {
        points += number(canvas.px(b.x[i])) + "," + number(canvas.py(b.y_low[i])) + " ";
      }
    }
    if (xs.size() >= 2) {
      svg << "<polygon class=\"band\" points=\"" << points << "\" fill=\"" << escape_xml(b.color)
          << "\" fill-opacity=\"" << b.opacity << "\" stroke=\"none\"/>\n";
    }
  }
  std::vector<std::string> colors;
  for (std::size_t k = 0; k < figure.series.size(); ++k) {
    const Series& s = figure.series[k];
    colors.push_back(s.color.empty() ? kPalette[k % kPaletteSize] : s.color);
    const std::string color = escape_xml(colors.back());
    if (s.marks != Marks::kMarkers) {
      for (const std::string& piece : polyline_pieces(canvas, s.x, s.y, x_log, y_log)) {
        svg << "<polyline class=\"series\" points=\"" << piece << "\" fill=\"none\" stroke=\""
            << color << "\" stroke-width=\"2\"" << dash_attribute(k) << "/>\n";
      }
    }
    if (s.marks != Marks::kLine) {
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!usable(s.x[i], x_log) || !usable(s.y[i], y_log)) continue;
        svg << marker_shape(k, canvas.px(s.x[i]), canvas.py(s.y[i]), color) << "\n";
      }
    }
  }
  for (const ReferenceLine& r : figure.reference_lines) {
    if (!usable(r.y, y_log) || !canvas.inside_y(r.y)) continue;
    svg << "<line class=\"reference\" x1=\"" << number(canvas.left()) << "\" y1=\""
        << number(canvas.py(r.y)) << "\" x2=\"" << number(canvas.right()) << "\" y2=\""
        << number(canvas.py(r.y)) << "\" stroke=\"" << escape_xml(r.color)
        << "\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>\n";
  }
  svg << "</g>\n";

  // legend
  svg << "<g class=\"legend\">\n";
  double row = canvas.top() + 8;
  const double lx = canvas.right() + 14;
  auto entry = [&](const std::string& label, const std::string& swatch) {
    svg << swatch << "<text class=\"legend-entry\" x=\"" << number(lx + 30) << "\" y=\""
        << number(row + 4) << "\">" << escape_xml(fit_text(label, 12, legend_text_width))
        << "</text>\n";
    row += 20;
  };
  for (std::size_t k = 0; k < figure.series.size(); ++k) {
    const std::string color = escape_xml(colors[k]);
    const Marks marks = figure.series[k].marks;
    std::string swatch;
    if (marks != Marks::kMarkers) {
      swatch += "<line x1=\"" + number(lx) + "\" y1=\"" + number(row) + "\" x2=\"" +
                number(lx + 22) + "\" y2=\"" + number(row) + "\" stroke=\"" + color +
                "\" stroke-width=\"2\"" + dash_attribute(k) + "/>";
    }
    if (marks != Marks::kLine) {
      swatch += marker_shape(k, lx + 11, row, color, "legend-marker");
    }
    entry(figure.series[k].label, swatch);
  }
  for (const ReferenceLine& r : figure.reference_lines) {
    entry(r.label, "<line x1=\"" + number(lx) + "\" y1=\"" + number(row) + "\" x2=\"" +
                       number(lx + 22) + "\" y2=\"" + number(row) + "\" stroke=\"" +
                       escape_xml(r.color) + "\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>");
  }
  for (const Band& b : figure.bands) {
    entry(b.label, "<rect x=\"" + number(lx) + "\" y=\"" + number(row - 6) +
                       "\" width=\"22\" height=\"12\" fill=\"" + escape_xml(b.color) +
                       "\" fill-opacity=\"" + std::to_string(b.opacity) + "\"/>");
  }
  svg << "</g>\n</svg>\n";
  // Every text gets an id (t0, t1, ...) so that a renderer can be asked for its box.
  std::string out = svg.str();
  int text_index = 0;
  for (std::size_t at = out.find("<text "); at != std::string::npos;
       at = out.find("<text ", at + 6)) {
    out.insert(at + 6, "id=\"t" + std::to_string(text_index++) + "\" ");
  }
  return out;
}

void write_svg(const std::string& path, const Figure& figure) {
  write_file_atomically(path, render_svg(figure));
}

}  // namespace proofline::plot
