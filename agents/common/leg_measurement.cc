#include "agents/common/leg_measurement.h"

#include <cmath>
#include <limits>

#include "agents/common/result.h"

namespace proofline::agents {

void LegMeasurement::add(double alpha_value, bool point_ok, const std::string& point_note,
                         const JointAngles& joints, double sin3, double arm, double plus,
                         double gamma) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  alpha.push_back(alpha_value);
  ok.push_back(point_ok);
  note.push_back(point_note);
  q.push_back(joints);
  abs_sin_theta3.push_back(point_ok ? sin3 : nan);
  sigma_arm.push_back(point_ok ? arm : nan);
  sigma_plus.push_back(point_ok ? plus : nan);
  sigma_gamma.push_back(point_ok ? gamma : nan);
  gamma_over_arm.push_back(point_ok ? gamma / arm : nan);
}

bool LegMeasurement::all_ok() const {
  for (bool point_ok : ok) {
    if (!point_ok) return false;
  }
  return true;
}

void add_leg_metrics(nlohmann::json& metrics, const LegMeasurement& leg,
                     const std::string& prefix) {
  metrics[prefix + "sigma_arm"] = series("alpha", leg.alpha, leg.sigma_arm);
  metrics[prefix + "sigma_plus"] = series("alpha", leg.alpha, leg.sigma_plus);
  metrics[prefix + "sigma_gamma"] = series("alpha", leg.alpha, leg.sigma_gamma);
  metrics[prefix + "gamma_over_arm"] = series("alpha", leg.alpha, leg.gamma_over_arm);
  metrics[prefix + "sin_theta3"] = series("alpha", leg.alpha, leg.abs_sin_theta3);
}

nlohmann::json leg_notes(const LegMeasurement& leg) {
  nlohmann::json q = nlohmann::json::array();
  for (const JointAngles& joints : leg.q) {
    nlohmann::json row = nlohmann::json::array();
    for (double angle : joints) row.push_back(number_or_null(angle));
    q.push_back(row);
  }
  nlohmann::json notes = {{"alpha", leg.alpha}, {"q", q}};
  bool any_note = false;
  for (const std::string& text : leg.note) any_note = any_note || !text.empty();
  if (any_note) notes["note"] = leg.note;
  return notes;
}

}  // namespace proofline::agents
