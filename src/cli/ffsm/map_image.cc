#include "src/cli/ffsm/map_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "src/cli/ffsm/unsigned_zero.h"
#include "src/plot/svg_plot.h"

namespace proofline::cli {
namespace {

constexpr int kMaxBlocks = 200;
constexpr int kPlot = 600;  // plot area (px)
constexpr int kLeft = 80, kTop = 50, kBar = 22, kBarGap = 30;
constexpr int kLevels = 64;

// Viridis at nine stops.
constexpr std::array<std::array<double, 3>, 9> kViridis = {{{68, 1, 84},
                                                            {71, 44, 122},
                                                            {59, 81, 139},
                                                            {44, 113, 142},
                                                            {33, 144, 141},
                                                            {39, 173, 129},
                                                            {92, 200, 99},
                                                            {170, 220, 50},
                                                            {253, 231, 37}}};

std::string color(int level) {
  const double t = static_cast<double>(level) / (kLevels - 1) * (kViridis.size() - 1);
  const int i = std::min(static_cast<int>(t), static_cast<int>(kViridis.size()) - 2);
  const double f = t - i;
  char text[8];
  int rgb[3];
  for (int c = 0; c < 3; ++c) {
    rgb[c] = static_cast<int>(std::lround(kViridis[i][c] * (1 - f) + kViridis[i + 1][c] * f));
  }
  std::snprintf(text, sizeof text, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return text;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", unsigned_zero(v));
  return text;
}

}  // namespace

std::string render_heat_map_svg(const HeatMap& map) {
  const int n = map.resolution;
  const int blocks = std::min(n, kMaxBlocks);
  // Block (bx, by) covers cells [bx·n/blocks, (bx+1)·n/blocks).
  std::vector<double> block(static_cast<size_t>(blocks) * blocks,
                            std::numeric_limits<double>::infinity());
  for (int j = 0; j < n; ++j) {
    const int by = static_cast<int>(static_cast<long long>(j) * blocks / n);
    for (int i = 0; i < n; ++i) {
      const int bx = static_cast<int>(static_cast<long long>(i) * blocks / n);
      double& b = block[static_cast<size_t>(by) * blocks + bx];
      b = std::min(b, map.values[static_cast<size_t>(j) * n + i]);
    }
  }
  double hi = 0.0, lo = std::numeric_limits<double>::infinity();
  for (double v : map.values) {
    hi = std::max(hi, v);
    if (v > 0.0) lo = std::min(lo, v);
  }
  if (!(hi > 0.0)) hi = 1.0;
  lo = std::max(std::min(lo, hi), hi * 1e-4);
  if (!(lo < hi)) lo = hi / 10.0;
  const double log_lo = std::log10(lo), log_hi = std::log10(hi);
  auto level_of = [&](double v) {
    const double t = v > 0.0 ? (std::log10(v) - log_lo) / (log_hi - log_lo) : 0.0;
    return std::clamp(static_cast<int>(t * (kLevels - 1) + 0.5), 0, kLevels - 1);
  };

  // The colour bar's labels (decades, the floor) set the column its title stands in.
  const std::string floor_label = "floor " + number(map.floor);
  double label_width = plot::text_width("1e-10", 13);
  if (map.floor > lo && map.floor < hi) {
    label_width = std::max(label_width, plot::text_width(floor_label, 13));
  }
  const int bar_title_x = kLeft + kPlot + kBarGap + kBar + 8 + static_cast<int>(label_width) + 8;
  const int width = bar_title_x + 24;
  const int height = kTop + kPlot + 70;
  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) +
         "\" height=\"" + std::to_string(height) +
         "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"13\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + std::to_string(kLeft + kPlot / 2) +
         "\" y=\"28\" text-anchor=\"middle\" font-size=\"15\">" + plot::escape_xml(map.title) +
         "</text>\n";
  // Cells: y grows upward in the plot (θ_J = −π at the bottom).
  const double cell = static_cast<double>(kPlot) / blocks;
  svg += "<g shape-rendering=\"crispEdges\">\n";
  for (int by = 0; by < blocks; ++by) {
    const double y = kTop + kPlot - (by + 1) * cell;
    int start = 0;
    while (start < blocks) {
      const int level = level_of(block[static_cast<size_t>(by) * blocks + start]);
      int end = start + 1;
      while (end < blocks && level_of(block[static_cast<size_t>(by) * blocks + end]) == level)
        ++end;
      svg += "<rect x=\"" + number(kLeft + start * cell) + "\" y=\"" + number(y) + "\" width=\"" +
             number((end - start) * cell) + "\" height=\"" + number(cell) + "\" fill=\"" +
             color(level) + "\"/>\n";
      start = end;
    }
  }
  svg += "</g>\n";
  svg += "<rect x=\"" + std::to_string(kLeft) + "\" y=\"" + std::to_string(kTop) + "\" width=\"" +
         std::to_string(kPlot) + "\" height=\"" + std::to_string(kPlot) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
  // Axis ticks at −π, −π/2, 0, π/2, π.
  const char* tick_labels[] = {"−π", "−π/2", "0", "π/2", "π"};
  for (int t = 0; t < 5; ++t) {
    const double f = t / 4.0;
    const double x = kLeft + f * kPlot, y = kTop + kPlot - f * kPlot;
    svg += "<line x1=\"" + number(x) + "\" y1=\"" + std::to_string(kTop + kPlot) + "\" x2=\"" +
           number(x) + "\" y2=\"" + std::to_string(kTop + kPlot + 6) + "\" stroke=\"black\"/>\n";
    svg += "<text x=\"" + number(x) + "\" y=\"" + std::to_string(kTop + kPlot + 21) +
           "\" text-anchor=\"middle\">" + tick_labels[t] + "</text>\n";
    svg += "<line x1=\"" + std::to_string(kLeft - 6) + "\" y1=\"" + number(y) + "\" x2=\"" +
           std::to_string(kLeft) + "\" y2=\"" + number(y) + "\" stroke=\"black\"/>\n";
    svg += "<text x=\"" + std::to_string(kLeft - 10) + "\" y=\"" + number(y + 4) +
           "\" text-anchor=\"end\">" + tick_labels[t] + "</text>\n";
  }
  svg += "<text x=\"" + std::to_string(kLeft + kPlot / 2) + "\" y=\"" +
         std::to_string(kTop + kPlot + 45) + "\" text-anchor=\"middle\">" +
         plot::escape_xml(map.x_label) + "</text>\n";
  svg += "<text transform=\"translate(22," + std::to_string(kTop + kPlot / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + plot::escape_xml(map.y_label) + "</text>\n";
  // Colour bar, log scale, with decade ticks and the floor.
  const int bar_x = kLeft + kPlot + kBarGap;
  for (int level = 0; level < kLevels; ++level) {
    const double h = static_cast<double>(kPlot) / kLevels;
    svg += "<rect x=\"" + std::to_string(bar_x) + "\" y=\"" +
           number(kTop + kPlot - (level + 1) * h) + "\" width=\"" + std::to_string(kBar) +
           "\" height=\"" + number(h + 0.5) + "\" fill=\"" + color(level) + "\"/>\n";
  }
  auto bar_y = [&](double v) {
    return kTop + kPlot - (std::log10(v) - log_lo) / (log_hi - log_lo) * kPlot;
  };
  for (int e = static_cast<int>(std::ceil(log_lo)); e <= static_cast<int>(std::floor(log_hi));
       ++e) {
    const double y = bar_y(std::pow(10.0, e));
    svg += "<line x1=\"" + std::to_string(bar_x + kBar) + "\" y1=\"" + number(y) + "\" x2=\"" +
           std::to_string(bar_x + kBar + 5) + "\" y2=\"" + number(y) + "\" stroke=\"black\"/>\n";
    svg += "<text x=\"" + std::to_string(bar_x + kBar + 8) + "\" y=\"" + number(y + 4) + "\">1e" +
           std::to_string(e) + "</text>\n";
  }
  if (map.floor > lo && map.floor < hi) {
    const double y = bar_y(map.floor);
    svg += "<line x1=\"" + std::to_string(bar_x - 4) + "\" y1=\"" + number(y) + "\" x2=\"" +
           std::to_string(bar_x + kBar + 4) + "\" y2=\"" + number(y) +
           "\" stroke=\"red\" stroke-width=\"2\"/>\n";
    svg += "<text id=\"floor-label\" x=\"" + std::to_string(bar_x + kBar + 8) + "\" y=\"" +
           number(y + 4) + "\" fill=\"red\">" + plot::escape_xml(floor_label) + "</text>\n";
  }
  svg += "<text id=\"bar-title\" transform=\"translate(" + std::to_string(bar_title_x) + "," +
         std::to_string(kTop + kPlot / 2) +
         ") rotate(90)\" text-anchor=\"middle\">σ_min(Γ) (log scale; " +
         (n > blocks ? "block minimum" : "per cell") + ", below " + number(lo) +
         " darkest)</text>\n";
  svg += "</svg>\n";
  return svg;
}

}  // namespace proofline::cli
