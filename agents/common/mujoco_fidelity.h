#pragma once
// The outcome-neutral check of the MuJoCo path: at α = 1 the self-written MJCF
// gives the same quantities as the job's own model file compiled by MuJoCo.

#include <nlohmann/json.hpp>
#include <vector>

#include "agents/common/configurations.h"
#include "agents/common/mujoco_arm.h"

namespace proofline::agents::mujoco_path {

/// The largest absolute difference between the two arms' J, Jv_bar, J⊕, Γ, σ_min of
/// J, J⊕ and Γ, and total mass, over `configurations`.
double max_quantity_difference(MujocoArm& mine, MujocoArm& live,
                               const std::vector<JointAngles>& configurations);

/// The check entry: passed when the difference is ≤ tolerance (1e-12).
nlohmann::json fidelity_check(double difference, int configurations, const std::string& live_model,
                              double tolerance = 1e-12);

}  // namespace proofline::agents::mujoco_path
