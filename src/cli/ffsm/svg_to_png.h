#pragma once
// Raster copies of our SVG pictures, drawn by librsvg + cairo (no rasteriser of our own).

#include <string>

namespace proofline::cli {

/// The PNG bytes of `svg` rendered at its intrinsic size. Throws std::runtime_error
/// with librsvg's message if the document cannot be rendered.
std::string render_svg_to_png(const std::string& svg);

}  // namespace proofline::cli
