#pragma once
// The grid studies of ffsm-study (haircut, jvbar, free-floating): one measurement per
// mass law × base mass × standoff × leg × α, aggregated over the grid. Engine-neutral:
// each engine supplies the points of one combination; this file reads the grid from
// the job and builds the metrics.
//
// Params: alpha; mass_laws (or mass_law, default linear); base_masses (kg, default the
// model's); standoffs (or standoff); legs (or leg, default fixed-bend).
//
// Metrics (series over α unless said):
//   haircut_low, haircut_high   min and max over the grid of σ_min(Γ)/σ_min(J);
//   jv_bar_ratio                max ‖Jv_bar‖₂/‖J‖₂;
//   sigma_star_low              min σ_min(J*) (free floating, dynamics.h);
//   star_net_gain (scalar)      min over the grid and over α > α_ref of
//                               σ_min(J*)(α)/σ_min(J*)(α_ref), α_ref = 1 when on the grid,
//                               else the first α.
// A skeptic's job (role "skeptic") also reports one variant per base mass × leg, the
// same metrics over laws × standoffs. Points whose IK failed are left out
// (notes.failed_points); an α with no point left is null.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "agents/common/job.h"
#include "agents/common/result.h"

namespace proofline::agents::study {

struct GridPoint {
  bool ok = false;
  double sigma_J = 0.0;
  double sigma_gamma = 0.0;
  double jv_bar_ratio = 0.0;  ///< ‖Jv_bar‖₂/‖J‖₂
  double sigma_star = 0.0;    ///< σ_min(J*)
};

struct GridCombination {
  std::string law;
  std::optional<double> base_mass;  ///< nullopt: the model's
  JointAngles standoff{};
  Leg leg = Leg::kFixedBend;
};

/// The points of one combination at `alphas`, in order.
using MeasureCombination =
    std::function<std::vector<GridPoint>(const GridCombination&, const std::vector<double>&)>;

/// Reads the grid, measures every combination, aggregates. The engine adds its checks
/// and notes to the result.
Measurement measure_grid(const Job& job, const MeasureCombination& measure);

}  // namespace proofline::agents::study
