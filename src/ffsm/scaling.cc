#include "src/ffsm/scaling.h"

#include <cmath>
#include <stdexcept>

namespace proofline::ffsm {
namespace {

// Scales the segment of `link_number` (1..n): its end placement, its CoM and
// its inertia, under `law`.
void scale_link(Model& model, int link_number, double alpha, MassLaw law,
                const ScaleOptions& options) {
  Vector3& segment = link_number < model.joints() ? model.joint_placement[link_number].translation
                                                  : model.frame_placement.translation;
  LinkInertia& link = model.link[link_number - 1];

  const double length = segment.norm();
  const Vector3 u = length > 0.0 ? Vector3(segment / length) : Vector3::UnitZ();
  const Matrix3 along = u * u.transpose();
  const Matrix3 across = Matrix3::Identity() - along;
  const double r = options.link_radius;
  const double length_1 = std::max(length, options.min_segment_length);
  const double length_alpha = std::max(alpha * length, options.min_segment_length);
  // The radius and length parts of the α = 1 cylinder of the same mass.
  const Matrix3 radius_part = link.mass * r * r * (0.5 * along + 0.25 * across);
  const Matrix3 length_part = link.mass * length_1 * length_1 / 12.0 * across;

  const double mass_factor = std::pow(alpha, mass_exponent(law));
  const double radius_factor = std::pow(alpha, 2 * radius_exponent(law));
  const double length_factor = (length_alpha * length_alpha) / (length_1 * length_1);
  link.inertia = mass_factor * (link.inertia + (radius_factor - 1.0) * radius_part +
                                (length_factor - 1.0) * length_part);
  link.mass *= mass_factor;
  link.com *= alpha;
  segment *= alpha;
}

}  // namespace

int mass_exponent(MassLaw law) {
  switch (law) {
    case MassLaw::kFixed:
      return 0;
    case MassLaw::kLinear:
      return 1;
    case MassLaw::kCubic:
      return 3;
  }
  return 0;
}

int radius_exponent(MassLaw law) { return law == MassLaw::kCubic ? 1 : 0; }

std::string mass_law_name(MassLaw law) {
  switch (law) {
    case MassLaw::kFixed:
      return "fixed";
    case MassLaw::kLinear:
      return "linear";
    case MassLaw::kCubic:
      return "cubic";
  }
  return "?";
}

std::optional<MassLaw> parse_mass_law(const std::string& name) {
  for (MassLaw law : {MassLaw::kFixed, MassLaw::kLinear, MassLaw::kCubic}) {
    if (name == mass_law_name(law)) return law;
  }
  return std::nullopt;
}

Model scale(const Model& model, double alpha, MassLaw law, const ScaleOptions& options) {
  if (!(std::isfinite(alpha) && alpha > 0.0)) {
    throw std::invalid_argument("expected α > 0 and finite, got " + std::to_string(alpha));
  }
  if (options.base_mass && !(std::isfinite(*options.base_mass) && *options.base_mass > 0.0)) {
    throw std::invalid_argument("expected a base mass > 0 and finite, got " +
                                std::to_string(*options.base_mass));
  }
  Model scaled = model;
  const int n = model.joints();
  if (options.scaled_links) {
    if (static_cast<int>(options.scaled_links->size()) != n) {
      throw std::invalid_argument("expected scaled_links for " + std::to_string(n) +
                                  " links, got " + std::to_string(options.scaled_links->size()));
    }
    for (int link = 1; link <= n; ++link) {
      if ((*options.scaled_links)[link - 1]) scale_link(scaled, link, alpha, law, options);
    }
  } else if (options.every_length) {
    for (int link = 1; link <= n; ++link) scale_link(scaled, link, alpha, law, options);
  } else {
    if (n < 3) {
      throw std::invalid_argument("expected scaled_links for a chain of " + std::to_string(n) +
                                  " links (the default scales links 2 and 3)");
    }
    scale_link(scaled, 2, alpha, law, options);
    scale_link(scaled, 3, alpha, law, options);
  }
  if (options.base_mass) {
    scaled.base.inertia *= *options.base_mass / scaled.base.mass;
    scaled.base.mass = *options.base_mass;
  }
  return scaled;
}

}  // namespace proofline::ffsm
