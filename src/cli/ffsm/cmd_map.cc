// ffsm map: σ_min of J, J⊕ and Γ on an N×N grid of two joints, the others fixed.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "src/cli/command_registry.h"
#include "src/cli/ffsm/ffsm_args.h"
#include "src/cli/ffsm/map_image.h"
#include "src/cli/ffsm/progress.h"
#include "src/cli/ffsm/svg_to_png.h"
#include "src/cli/ffsm/unsigned_zero.h"
#include "src/common/atomic_file.h"
#include "src/common/error.h"
#include "src/ffsm/conditioning.h"
#include "src/ffsm/sigma_map.h"

namespace proofline::cli {
namespace {

constexpr int kMaxResolution = 4000;

struct Options {
  ffsm_args::ModelOptions model;
  std::vector<std::string> q;
  std::vector<std::string> axes;
  std::string resolution;
  std::string floor = "0.025";
  std::string out;
  std::string image;
  std::string quantity = "Gamma";
  bool json = false;
  bool quiet = false;
};

// The mapped quantity: which σ_min the summary, --json and --image describe.
enum class Quantity { kJ, kJPlus, kGamma, kJStar };

Quantity parse_quantity(const std::string& text) {
  if (text == "J") return Quantity::kJ;
  if (text == "J_plus") return Quantity::kJPlus;
  if (text == "Gamma") return Quantity::kGamma;
  if (text == "J_star") return Quantity::kJStar;
  throw InputError("--quantity: expected J, J_plus, Gamma or J_star, found '" + text + "'");
}

double value_of(const ffsm::SigmaMinima& c, Quantity quantity) {
  switch (quantity) {
    case Quantity::kJ:
      return c.J;
    case Quantity::kJPlus:
      return c.J_plus;
    case Quantity::kGamma:
      return c.gamma;
    case Quantity::kJStar:
      return c.J_star;
  }
  return c.gamma;
}

// "Gamma" -> "Γ", "J_star" -> "J*" for titles.
std::string symbol_of(Quantity quantity) {
  switch (quantity) {
    case Quantity::kJ:
      return "J";
    case Quantity::kJPlus:
      return "J⊕";
    case Quantity::kGamma:
      return "Γ";
    case Quantity::kJStar:
      return "J*";
  }
  return "Γ";
}

using Grid = ffsm::SigmaMap;

double cell_centre(int k, int n) { return ffsm::map_cell_centre(k, n); }

int parse_axis(const std::string& text, int position, int joints) {
  const std::string what = "--joints value " + std::to_string(position);
  const double v = ffsm_args::parse_finite(text, what);
  if (v != std::floor(v) || v < 1 || v > joints) {
    throw InputError(what + ": expected a joint number 1.." + std::to_string(joints) + ", found '" +
                     text + "'");
  }
  return static_cast<int>(v) - 1;
}

void append_number(std::string& out, double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, result.ptr);
}

std::string csv(const Grid& grid, bool with_star) {
  const std::string ti = "theta" + std::to_string(grid.axis_i + 1);
  const std::string tj = "theta" + std::to_string(grid.axis_j + 1);
  std::string out = ti + "," + tj + ",sigma_min_J,sigma_min_J_plus,sigma_min_Gamma" +
                    (with_star ? ",sigma_min_J_star\n" : "\n");
  out.reserve(out.size() + grid.cells.size() * 90);
  for (int j = 0; j < grid.resolution; ++j) {
    for (int i = 0; i < grid.resolution; ++i) {
      const ffsm::SigmaMinima& c = grid.cells[static_cast<size_t>(j) * grid.resolution + i];
      append_number(out, cell_centre(i, grid.resolution));
      out += ',';
      append_number(out, cell_centre(j, grid.resolution));
      out += ',';
      append_number(out, c.J);
      out += ',';
      append_number(out, c.J_plus);
      out += ',';
      append_number(out, c.gamma);
      if (with_star) {
        out += ',';
        append_number(out, c.J_star);
      }
      out += '\n';
    }
  }
  return out;
}

void run(const Options& options) {
  const ffsm::Model model = ffsm_args::load(options.model);
  const ffsm::JointVector q = ffsm_args::parse_joints(options.q, "--q", model.joints());
  if (options.axes.size() != 2) {
    throw InputError("--joints: expected two joint numbers I,J, found " +
                     std::to_string(options.axes.size()) + " values");
  }
  ffsm::SigmaMapRequest request;
  request.axis_i = parse_axis(options.axes[0], 1, model.joints());
  request.axis_j = parse_axis(options.axes[1], 2, model.joints());
  if (request.axis_i == request.axis_j)
    throw InputError("--joints: expected two different joints, found " +
                     std::to_string(request.axis_i + 1) + " twice");
  const double resolution = ffsm_args::parse_finite(options.resolution, "--resolution");
  if (resolution != std::floor(resolution) || resolution < 1 || resolution > kMaxResolution) {
    throw InputError("--resolution: expected an integer 1.." + std::to_string(kMaxResolution) +
                     ", found '" + options.resolution + "'");
  }
  request.resolution = static_cast<int>(resolution);
  const double floor = ffsm_args::parse_finite(options.floor, "--floor");
  if (floor < 0) throw InputError("--floor: expected a number >= 0, found '" + options.floor + "'");
  auto ends_with = [](const std::string& text, const std::string& suffix) {
    return text.size() >= suffix.size() &&
           text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  const bool png = ends_with(options.image, ".png");
  if (!options.image.empty() && !png && !ends_with(options.image, ".svg")) {
    throw InputError("--image: expected a file name ending in .svg or .png, found '" +
                     options.image + "'");
  }
  const Quantity quantity = parse_quantity(options.quantity);
  const bool with_star = quantity == Quantity::kJStar;

  Progress progress("ffsm map", request.resolution, options.quiet);
  request.with_star = with_star;
  request.threads = std::max(1u, std::min(std::thread::hardware_concurrency(), 8u));
  request.row_done = [&progress] { progress.advance(); };
  const Grid grid = ffsm::compute_sigma_map(model, q, request);
  progress.finish();

  double min_gamma = std::numeric_limits<double>::infinity(), sum = 0.0;
  long long below = 0;
  size_t argmin = 0;
  for (size_t k = 0; k < grid.cells.size(); ++k) {
    const double g = value_of(grid.cells[k], quantity);
    if (g < min_gamma) min_gamma = g, argmin = k;
    sum += g;
    if (g < floor) ++below;
  }
  const double mean = sum / static_cast<double>(grid.cells.size());

  if (!options.out.empty()) write_file_atomically(options.out, csv(grid, with_star));
  if (!options.image.empty()) {
    HeatMap map;
    map.resolution = grid.resolution;
    map.values.reserve(grid.cells.size());
    for (const ffsm::SigmaMinima& c : grid.cells) map.values.push_back(value_of(c, quantity));
    map.x_label = "θ" + std::to_string(grid.axis_i + 1) + " (rad)";
    map.y_label = "θ" + std::to_string(grid.axis_j + 1) + " (rad)";
    map.title = "σ_min(" + symbol_of(quantity) + "), " + model.name + ", other joints at --q";
    map.floor = floor;
    const std::string svg = render_heat_map_svg(map);
    write_file_atomically(options.image, png ? render_svg_to_png(svg) : svg);
  }

  const long long cells = static_cast<long long>(grid.cells.size());
  if (options.json) {
    // The keys keep their Gamma names for the default quantity; "quantity" says which.
    const std::string suffix = quantity == Quantity::kGamma ? "gamma" : options.quantity;
    nlohmann::json out = {{"cells", cells},
                          {"min_sigma_" + suffix, min_gamma},
                          {"mean_sigma_" + suffix, mean},
                          {"below_floor", below}};
    if (quantity != Quantity::kGamma) out["quantity"] = options.quantity;
    std::cout << json_text(out) << "\n";
    return;
  }
  const int ai = static_cast<int>(argmin % grid.resolution),
            aj = static_cast<int>(argmin / grid.resolution);
  char line[200];
  std::cout << "model        " << ffsm_args::describe(model) << "\n";
  std::snprintf(line, sizeof line,
                "grid         theta%d x theta%d, %d x %d cell centres over (-pi, pi)\n",
                grid.axis_i + 1, grid.axis_j + 1, grid.resolution, grid.resolution);
  std::cout << line << "cells        " << cells << "\n";
  std::snprintf(line, sizeof line,
                "sigma_min(%s): min %.6g at (theta%d, theta%d) = (%.6g, %.6g), mean %.6g\n",
                options.quantity.c_str(), unsigned_zero(min_gamma), grid.axis_i + 1,
                grid.axis_j + 1, unsigned_zero(cell_centre(ai, grid.resolution)),
                unsigned_zero(cell_centre(aj, grid.resolution)), unsigned_zero(mean));
  std::cout << line;
  std::snprintf(line, sizeof line, "below floor  %lld cells (%.4g %%) with sigma_min(%s) < %g\n",
                below, 100.0 * static_cast<double>(below) / static_cast<double>(cells),
                options.quantity.c_str(), floor);
  std::cout << line;
  if (!options.out.empty()) std::cout << "csv          " << options.out << "\n";
  if (!options.image.empty()) std::cout << "image        " << options.image << "\n";
}

void add_map(CLI::App& app) {
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "map", "sigma_min of J, J+ and Gamma on an N x N grid of two joints (others at --q)");
  ffsm_args::add_model_options(*cmd, options->model);
  cmd->add_option("--q", options->q,
                  "Joint angles q1,...,qn (rad), one per joint; the two mapped ones are ignored")
      ->required()
      ->delimiter(',');
  cmd->add_option("--joints,--axes", options->axes, "The two mapped joints I,J (1-based)")
      ->required()
      ->delimiter(',');
  cmd->add_option("--resolution", options->resolution, "N: cells per axis")->required();
  cmd->add_option("--floor", options->floor, "sigma_min(Gamma) floor counted in below_floor")
      ->capture_default_str();
  cmd->add_option("--out", options->out, "Write every cell to FILE.csv");
  cmd->add_option("--image", options->image,
                  "Write a heat map of sigma_min(Gamma) to FILE.svg or FILE.png");
  cmd->add_option("--quantity", options->quantity,
                  "The sigma_min summarised, counted and drawn: J, J_plus, Gamma or J_star "
                  "(the free-floating generalized Jacobian; adds a CSV column)")
      ->capture_default_str();
  cmd->add_flag("--json", options->json,
                "Print JSON (cells, min_sigma_Q, mean_sigma_Q, below_floor; Q = gamma for the "
                "default quantity, else the quantity, also named in \"quantity\")");
  cmd->add_flag("--quiet", options->quiet, "No progress line on a terminal's stderr");
  set_run(*cmd, [options] {
    run(*options);
    return 0;
  });
}

const CommandRegistration kRegistration("ffsm", 20, add_map);

}  // namespace
}  // namespace proofline::cli
