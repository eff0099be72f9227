#include "src/ffsm/ik.h"

#include <Eigen/QR>
#include <cmath>
#include <cstdio>

#include "src/ffsm/kinematics.h"
#include "src/ffsm/ur_ik.h"

namespace proofline::ffsm {
namespace {

constexpr double kMinDamping = 1e-12;
constexpr double kPostureDecrease = 0.5;

std::string format(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

using JointMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>;

// One damped-least-squares step. n ≤ 6: (JᵀJ + λI)·δ = Jᵀe (Levenberg–Marquardt).
// n > 6 (redundant): δ = Jᵀ(JJᵀ + λI)⁻¹e, the damped minimum-norm step, plus the
// posture term P·k·(posture − q) with P = I − J⁺J the projector onto J's null space
// (J⁺ by a complete orthogonal decomposition, rank-revealing at a singularity), so
// the posture pull changes the camera pose only at second order.
// The posture term is returned apart (zero for n ≤ 6): a trial with it that does not
// halve the residual is retried without it, so the term can never stall convergence.
JointVector ik_step(const ArmJacobian& jacobian, const Vector6& error, double damping,
                    const JointVector& q, const JointVector& posture, const IkOptions& options,
                    JointVector& posture_step) {
  const int n = static_cast<int>(jacobian.cols());
  posture_step = JointVector::Zero(n);
  if (n <= 6) {
    JointMatrix normal = jacobian.transpose() * jacobian;
    normal.diagonal().array() += damping;
    return normal.ldlt().solve(jacobian.transpose() * error);
  }
  Matrix6 normal = jacobian * jacobian.transpose();
  normal.diagonal().array() += damping;
  const JointVector step = jacobian.transpose() * normal.ldlt().solve(error);
  if (options.posture_gain > 0.0) {
    const Eigen::MatrixXd pseudo_inverse =
        Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(Eigen::MatrixXd(jacobian))
            .pseudoInverse();
    const JointMatrix projector =
        JointMatrix::Identity(n, n) - JointMatrix(pseudo_inverse * jacobian);
    posture_step = projector * (options.posture_gain * (posture - q));
  }
  return step;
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
  const JointVector posture = options.posture ? *options.posture : seed;
  if (posture.size() != seed.size() || !posture.allFinite()) {
    summary.termination = IkTermination::kInvalidInput;
    summary.reason =
        "the posture does not have " + std::to_string(seed.size()) + " finite joint angles";
    summary.residual = summary.initial_residual = NAN;
    return summary;
  }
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
    JointVector posture_step;
    const JointVector task_step =
        ik_step(jacobian, error, damping, q, posture, options, posture_step);
    JointVector trial = q + task_step + posture_step;
    forward_kinematics(model, data, Pose::identity(), trial);
    Vector6 trial_error = pose_error(data.frame_pose, target);
    double trial_residual = trial_error.norm();
    // The posture pull is kept only where the step still at least halves the residual,
    // so that Gauss–Newton's fast final convergence is not traded for the posture.
    if (!(trial_residual < kPostureDecrease * residual) && !posture_step.isZero(0.0)) {
      trial = q + task_step;
      forward_kinematics(model, data, Pose::identity(), trial);
      trial_error = pose_error(data.frame_pose, target);
      trial_residual = trial_error.norm();
    }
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
  for (int j = 0; j < q.size(); ++j) summary.q[j] = wrap_angle(q[j]);
  return summary;
}

}  // namespace proofline::ffsm
