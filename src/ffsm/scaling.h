#pragma once
// The link-length scaling family of docs/design.md §3: lengthen the arm by α under a mass
// law and get a new, self-consistent Model.
//
// What α changes (link k's segment runs from its joint origin to the next joint
// origin, i.e. joint_placement[k].translation, or frame_placement for link n):
// - the segments of links 2 and 3 (A2, A3), or, with `every_length`, of links 1–n
//   (d1, A2, A3, d4, d5, d6) — the shoulder mount on the base never changes;
// - the centre of mass of every scaled link, scaled with its segment (it lies along it);
// - the mass of every scaled link, ∝ α^k, and its inertia, recomputed from a solid
//   cylinder along the segment whose radius ∝ α^p and whose length is
//   max(α·segment, min_segment_length).
// The recomputation is written as the model's inertia plus the change of the
// cylinder: I(α) = α^k·[I + (α^{2p} − 1)·I_radius + (L(α)²/L(1)² − 1)·I_length], with
// I_radius, I_length the radius and length parts of the unscaled cylinder. For a
// model whose link inertia is that cylinder (the default model) this is the
// scaled cylinder exactly; for any model it is exactly the input at α = 1.
//
// Mass laws (mass ∝ α^k, radius ∝ α^p):
//   fixed  k = 0, p = 0   same links, longer;
//   linear k = 1, p = 0   constant cross-section;
//   cubic  k = 3, p = 1   geometric similarity.

#include <optional>
#include <string>
#include <vector>

#include "src/ffsm/model.h"

namespace proofline::ffsm {

enum class MassLaw { kFixed, kLinear, kCubic };

/// k of mass ∝ α^k.
int mass_exponent(MassLaw law);
/// p of radius ∝ α^p.
int radius_exponent(MassLaw law);
/// "fixed", "linear", "cubic".
std::string mass_law_name(MassLaw law);
/// The law named `name`; std::nullopt for any other text.
std::optional<MassLaw> parse_mass_law(const std::string& name);

struct ScaleOptions {
  /// Scale every arm length (d1, A2, A3, d4, d5, d6), not only A2 and A3.
  bool every_length = false;
  /// When set (n entries), exactly these links (1..n at 0..n−1) are scaled, whatever
  /// every_length says (a claim's "scaled_links"). The default {2, 3} is the same as unset.
  std::optional<std::vector<bool>> scaled_links;
  /// Replace the base mass (kg, > 0); its inertia scales with it (same shape).
  std::optional<double> base_mass;
  /// Radius of the links' cylinders at α = 1 (m), as in the default model.
  double link_radius = 0.04;
  /// Shortest cylinder length used for an inertia (m), as in the default model.
  double min_segment_length = 0.02;
};

/// The model with its arm lengthened by `alpha` under `law`. At α = 1 (and no base
/// mass override) every field equals the input's exactly (names included).
/// \throws std::invalid_argument "expected α > 0 and finite, got …" (also for a base
///         mass that is not positive and finite).
Model scale(const Model& model, double alpha, MassLaw law, const ScaleOptions& options = {});

}  // namespace proofline::ffsm
