#include "src/ffsm/ik.h"

#include <cmath>
#include <cstdio>

#include "src/ffsm/kinematics.h"
#include "src/ffsm/ur_ik.h"

namespace proofline::ffsm {
namespace {

constexpr double kMinDamping = 1e-12;

std::string format(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

}  // namespace

Vector6 pose_error(const Pose& current, const Pose& target) {
  Vector6 error;
  error.head<3>() = current.rotation.transpose() * (target.translation - current.translation);
  const Eigen::AngleAxisd rotation(Matrix3(current.rotation.transpose() * target.rotation));
  error.tail<3>() = rotation.angle() * rotation.axis();
  return error;
}

std::string IkSummary::brief_report() const {
  return std::string(converged ? "IK converged: " : "IK failed: ") + std::to_string(iterations) +
         " iterations, residual " + format(residual) + " (from " + format(initial_residual) + ")" +
         (converged ? "" : ": " + reason);
}

IkSummary solve_ik(const Model& model, Data& data, const Pose& target, const JointVector& seed,
                   const IkOptions& options) {
  IkSummary summary;
  summary.q = seed;
  if (!target.rotation.allFinite() || !target.translation.allFinite() || !seed.allFinite()) {
    summary.termination = IkTermination::kInvalidInput;
    summary.reason = "the target pose or the seed is not finite";
    summary.residual = summary.initial_residual = NAN;
    return summary;
  }
  JointVector q = seed;
  forward_kinematics(model, data, Pose::identity(), q);
  Vector6 error = pose_error(data.frame_pose, target);
  double residual = error.norm();
  summary.initial_residual = residual;
  double damping = options.initial_damping;
  summary.termination = IkTermination::kMaxIterations;
  auto budget_reason = [&](double residual_now) {
    return "iteration budget of " + std::to_string(options.max_iterations) +
           " spent with the residual at " + format(residual_now);
  };
  for (int iteration = 0;; ++iteration) {
    if (residual <= options.tolerance) {
      summary.termination = IkTermination::kConverged;
      summary.reason = "residual below the tolerance " + format(options.tolerance);
      break;
    }
    if (iteration >= options.max_iterations) {
      summary.reason = budget_reason(residual);
      break;
    }
    summary.iterations = iteration + 1;
    const ArmJacobian jacobian = frame_jacobian(model, data, ReferenceFrame::LOCAL);
    Matrix6 normal = jacobian.transpose() * jacobian;
    normal.diagonal().array() += damping;
    const JointVector step = normal.ldlt().solve(jacobian.transpose() * error);
    const JointVector trial = q + step;
    forward_kinematics(model, data, Pose::identity(), trial);
    const Vector6 trial_error = pose_error(data.frame_pose, target);
    const double trial_residual = trial_error.norm();
    if (trial_residual < residual) {
      const bool stalled = residual - trial_residual < options.function_tolerance * residual &&
                           trial_residual > options.tolerance;
      q = trial;
      error = trial_error;
      residual = trial_residual;
      damping = std::max(damping * 0.1, kMinDamping);
      if (!stalled) continue;
    } else {
      damping *= 10.0;
      forward_kinematics(model, data, Pose::identity(), q);  // back to the accepted point
      if (damping <= options.max_damping) continue;
    }
    summary.termination = IkTermination::kNoProgress;
    summary.reason = "the residual stopped decreasing at " + format(residual) + " (position " +
                     format(error.head<3>().norm()) + " m, rotation " +
                     format(error.tail<3>().norm()) + " rad): the pose is likely out of reach";
    break;
  }
  summary.converged = summary.termination == IkTermination::kConverged;
  summary.residual = residual;
  for (int j = 0; j < kJoints; ++j) summary.q[j] = wrap_angle(q[j]);
  return summary;
}

}  // namespace proofline::ffsm
