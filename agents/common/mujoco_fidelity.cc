#include "agents/common/mujoco_fidelity.h"

#include <algorithm>
#include <cmath>

#include "agents/common/result.h"

namespace proofline::agents::mujoco_path {

double max_quantity_difference(MujocoArm& mine, MujocoArm& live,
                               const std::vector<JointAngles>& configurations) {
  double difference = 0.0;
  for (const JointAngles& q : configurations) {
    const ArmQuantities a = mine.evaluate(q);
    const ArmQuantities b = live.evaluate(q);
    difference = std::max(
        {difference, (a.J - b.J).cwiseAbs().maxCoeff(), (a.Jv_bar - b.Jv_bar).cwiseAbs().maxCoeff(),
         (a.J_plus - b.J_plus).cwiseAbs().maxCoeff(), (a.gamma - b.gamma).cwiseAbs().maxCoeff(),
         std::abs(a.sigma_min_J - b.sigma_min_J), std::abs(a.sigma_min_J_plus - b.sigma_min_J_plus),
         std::abs(a.sigma_min_gamma - b.sigma_min_gamma), std::abs(a.total_mass - b.total_mass)});
  }
  return difference;
}

nlohmann::json fidelity_check(double difference, int configurations, const std::string& live_model,
                              double tolerance) {
  return check(
      "at alpha = 1 my model's quantities equal the live model's to " + short_number(tolerance),
      difference <= tolerance,
      "self-written MJCF at alpha = 1 vs " + live_model +
          " through MuJoCo: max |difference| of J, Jv_bar, J+, Gamma, sigma_min and "
          "total mass " +
          short_number(difference) + " over " + std::to_string(configurations) + " configurations");
}

}  // namespace proofline::agents::mujoco_path
