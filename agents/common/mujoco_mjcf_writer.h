#pragma once
// The independent computing path, step 2: the scaled arm as MJCF text, written from
// the DH table and the mass law, compiled by MuJoCo (mj_loadXML).
//
// This path's own assumptions (rebuild-mujoco's, stated in agents/README.md):
// - α multiplies the segments of links 2 and 3 (DH rows 2 and 3: A2 and A3); the
//   shoulder mount, d1, d4, d5, d6 and the twist angles never change;
// - the CoM of a scaled link is the model's CoM times α (it lies along the segment);
// - a scaled link's mass is m·α^k and its inertia is recomputed from scratch as a
//   solid cylinder along its segment: radius r0·α^p (r0 = 0.04 m), length
//   max(α·segment, 0.02 m); mass laws fixed (k = 0, p = 0), linear (k = 1, p = 0),
//   cubic (k = 3, p = 1);
// - unscaled links and the base keep the model's inertials exactly; a base mass
//   override scales the base inertia with the mass (same shape).
// Numbers are written with 17 significant digits, so MuJoCo reads back exactly
// the doubles computed here.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "agents/common/mujoco_arm_description.h"
#include "src/mjcf/compile.h"

namespace proofline::agents::mujoco_path {

/// mass ∝ α^mass_exponent, cylinder radius ∝ α^radius_exponent.
struct MassLawExponents {
  int mass_exponent = 0;
  int radius_exponent = 0;
};

/// The exponents of "fixed", "linear" or "cubic"; InputError for any other name.
MassLawExponents mass_law_exponents(const std::string& name);

struct ScaledArmOptions {
  MassLawExponents law;
  /// Replaces the base mass (kg, > 0) when set.
  std::optional<double> base_mass;
  double link_radius = 0.04;         ///< m, cylinder radius at α = 1
  double min_segment_length = 0.02;  ///< m, shortest cylinder length for an inertia
  /// Links (1..6 at 0..5) whose length α multiplies. The DH writer supports only the
  /// default (links 2 and 3); mujoco_scaled_model.h any set.
  /// One flag per hinge (mujoco_scaled_model.h); empty: links 2 and 3.
  std::vector<bool> scaled_links;
};

/// The MJCF of `arm` with links 2 and 3 lengthened by `alpha` (> 0).
/// \throws std::invalid_argument "expected α > 0 and finite, got …".
std::string scaled_mjcf(const ArmDescription& arm, double alpha, const ScaledArmOptions& options);

/// Compiles MJCF text through the guarded src/mjcf compile (InputError naming `name`).
using mjcf::compile_mjcf_text;

}  // namespace proofline::agents::mujoco_path
