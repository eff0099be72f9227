#pragma once
// The heat-map picture of `ffsm map`: an SVG with labelled axes and a colour bar.

#include <string>
#include <vector>

namespace proofline::cli {

struct HeatMap {
  int resolution = 0;          ///< N: values has N×N entries, row-major by θ_J then θ_I
  std::vector<double> values;  ///< σ_min(Γ) per cell
  std::string x_label;         ///< e.g. "θ3 (rad)"
  std::string y_label;
  std::string title;
  double floor = 0.0;  ///< drawn on the colour bar
};

/// The SVG document. Cells are aggregated to at most 200×200 blocks, each showing
/// the smallest σ of its cells (so thin singular curves stay visible); colours
/// follow log10 σ over [max(σ_max·1e-4, σ_min), σ_max]; rows are run-length merged.
std::string render_heat_map_svg(const HeatMap& map);

}  // namespace proofline::cli
