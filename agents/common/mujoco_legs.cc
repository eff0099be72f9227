#include "agents/common/mujoco_legs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "agents/common/configurations.h"
#include "agents/common/mujoco_scaled_model.h"

namespace proofline::agents::mujoco_path {
namespace {

void add_point(LegMeasurement& leg, int elbow, double alpha, bool ok, const std::string& note,
               const JointAngles& q, const ArmQuantities& quantities) {
  leg.add(alpha, ok, note, q, std::abs(std::sin(q[elbow])), quantities.sigma_min_J,
          quantities.sigma_min_J_plus, quantities.sigma_min_gamma);
}

}  // namespace

MujocoArm& MujocoFamily::at(double alpha) {
  std::unique_ptr<MujocoArm>& arm = compiled_[alpha];
  if (!arm && live_ != nullptr) {
    char name[96];
    std::snprintf(name, sizeof name, "%s scaled in place, alpha %.6g", live_->source().c_str(),
                  alpha);
    arm = std::make_unique<MujocoArm>(scaled_model(*live_, alpha, options_), name, live_->frame());
  }
  if (!arm) {
    char name[64];
    std::snprintf(name, sizeof name, "scaled_arm_alpha_%.6g.xml", alpha);
    arm = std::make_unique<MujocoArm>(compile_mjcf_text(scaled_mjcf(arm_, alpha, options_), name),
                                      name);
  }
  return *arm;
}

const char* MujocoFamily::method() const {
  return live_ != nullptr ? "in-place edit of the compiled model (mujoco_scaled_model.h)"
                          : "DH writer (mujoco_mjcf_writer.h)";
}

// The family before its elbow joint is set (family_for_job's first step).
MujocoFamily family_for_model(const Job& job, const MujocoArm& live, ScaledArmOptions options);

MujocoFamily family_for_job(const Job& job, const MujocoArm& live, ScaledArmOptions options) {
  MujocoFamily family = family_for_model(job, live, std::move(options));
  if (job.has("elbow_joint") || live.joints() >= 3) {
    std::vector<std::string> names;
    for (int i = 0; i < live.joints(); ++i) names.push_back(live.joint_name(i));
    family.set_elbow_joint(elbow_joint_index(job, names));
  } else {
    family.set_elbow_joint(0);
  }
  return family;
}

MujocoFamily family_for_model(const Job& job, const MujocoArm& live, ScaledArmOptions options) {
  options.scaled_links = scaled_links_of(job, live);
  if (!job.has("scaled_links") && !job.has("frame")) {
    // Not in DH form: the in-place edit below.
    if (std::optional<ArmDescription> description = describe_arm(live.model(), live.source()))
      return MujocoFamily(std::move(*description), std::move(options));
  }
  return MujocoFamily(live, std::move(options));
}

LegMeasurement fixed_bend_leg(MujocoFamily& family, const std::vector<double>& alphas,
                              const JointAngles& q) {
  LegMeasurement leg;
  for (double alpha : alphas) {
    MujocoArm& arm = family.at(alpha);
    add_point(leg, family.elbow_joint(), alpha, true, "", q, arm.evaluate(q));
  }
  return leg;
}

LegMeasurement fixed_standoff_leg(MujocoFamily& family, const std::vector<double>& alphas,
                                  const CameraPose& target, const JointAngles& reference,
                                  const StandoffOptions& options) {
  // Solve at every grid point by continuation from α = 1 outward on each side.
  struct Solved {
    DlsResult result;
    ArmQuantities quantities;
  };
  std::map<double, Solved> solved;
  MujocoArm& unscaled = family.at(1.0);
  const DlsResult start = solve_camera_pose(unscaled, target, reference, options.dls);
  const Solved at_one{start, unscaled.evaluate(start.q)};
  for (int side : {+1, -1}) {
    std::vector<double> goals;
    for (double alpha : alphas) {
      if ((side > 0 && alpha >= 1.0) || (side < 0 && alpha < 1.0)) goals.push_back(alpha);
    }
    std::sort(goals.begin(), goals.end());
    if (side < 0) std::reverse(goals.begin(), goals.end());
    double current = 1.0;
    JointAngles seed = start.q;
    for (double goal : goals) {
      const int steps =
          static_cast<int>(std::ceil(std::abs(goal - current) / options.max_alpha_step));
      if (steps == 0) solved[goal] = at_one;
      for (int k = 1; k <= steps; ++k) {
        const double alpha = k == steps ? goal : current + (goal - current) * k / steps;
        MujocoArm& arm = family.at(alpha);
        const DlsResult result = solve_camera_pose(arm, target, seed, options.dls);
        seed = result.q;
        if (k == steps) solved[goal] = Solved{result, arm.evaluate(result.q)};
      }
      current = goal;
    }
  }
  LegMeasurement leg;
  for (double alpha : alphas) {
    const Solved& point = solved.at(alpha);
    add_point(leg, family.elbow_joint(), alpha, point.result.converged,
              point.result.converged ? point.result.reason : "IK failed: " + point.result.reason,
              point.result.q, point.quantities);
  }
  return leg;
}

}  // namespace proofline::agents::mujoco_path
