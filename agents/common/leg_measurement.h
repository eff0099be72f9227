#pragma once
// One leg of the CoM-cancellation study as both computing paths report it, and its
// metrics in the result document.
//
// A point whose IK failed has ok = false, NaN quantities (written as null) and the
// reason in note.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agents/common/job.h"

namespace proofline::agents {

struct LegMeasurement {
  std::vector<double> alpha;
  std::vector<bool> ok;
  std::vector<std::string> note;  ///< IK summary or why the point failed; empty for none
  std::vector<JointAngles> q;     ///< joint angles used (rad)
  std::vector<double> abs_sin_theta3;
  std::vector<double> sigma_arm;       ///< σ_min(J)
  std::vector<double> sigma_plus;      ///< σ_min(J⊕)
  std::vector<double> sigma_gamma;     ///< σ_min(Γ)
  std::vector<double> gamma_over_arm;  ///< σ_min(Γ)/σ_min(J)

  /// Appends one point (NaN for every quantity when !ok).
  void add(double alpha_value, bool point_ok, const std::string& point_note,
           const JointAngles& joints, double sin3, double arm, double plus, double gamma);
  bool all_ok() const;
};

/// Adds PREFIX + {sigma_arm, sigma_plus, sigma_gamma, gamma_over_arm, sin_theta3}
/// as series over "alpha".
void add_leg_metrics(nlohmann::json& metrics, const LegMeasurement& leg, const std::string& prefix);

/// The per-point notes of a leg: {"alpha": [...], "q": [[...]...], "note": [...]}.
nlohmann::json leg_notes(const LegMeasurement& leg);

}  // namespace proofline::agents
