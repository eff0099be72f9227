#include "agents/common/mujoco_ik.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

namespace proofline::agents::mujoco_path {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

Vector6 pose_error(const CameraPose& current, const CameraPose& target) {
  Vector6 e;
  e.head<3>() = current.rotation.transpose() * (target.position - current.position);
  const Eigen::AngleAxisd rotation(current.rotation.transpose() * target.rotation);
  e.tail<3>() = rotation.angle() * rotation.axis();
  return e;
}

std::string describe(const char* what, int iterations, double residual) {
  char text[128];
  std::snprintf(text, sizeof text, "DLS %s: %d iterations, residual %.2g", what, iterations,
                residual);
  return text;
}

}  // namespace

DlsResult solve_camera_pose(MujocoArm& arm, const CameraPose& target, const JointAngles& seed,
                            const DlsOptions& options) {
  DlsResult result;
  result.q = seed;
  CameraPose camera;
  Matrix6 J;
  arm.camera_and_jacobian(result.q, camera, J);
  Vector6 e = pose_error(camera, target);
  result.residual = e.norm();
  double damping = options.initial_damping;
  while (result.iterations < options.max_iterations) {
    if (result.residual <= options.tolerance) {
      result.converged = true;
      result.reason = describe("converged", result.iterations, result.residual);
      return result;
    }
    ++result.iterations;
    bool accepted = false;
    while (!accepted) {
      const Eigen::MatrixXd normal =
          J.transpose() * J + damping * Eigen::MatrixXd::Identity(J.cols(), J.cols());
      const Eigen::VectorXd step = normal.ldlt().solve(J.transpose() * e);
      JointAngles trial = result.q;
      for (int i = 0; i < step.size(); ++i) trial[i] += step[i];
      CameraPose trial_camera;
      Matrix6 trial_J;
      arm.camera_and_jacobian(trial, trial_camera, trial_J);
      const Vector6 trial_e = pose_error(trial_camera, target);
      if (trial_e.norm() < result.residual) {
        result.q = trial;
        e = trial_e;
        J = trial_J;
        result.residual = trial_e.norm();
        damping = std::max(damping / 10.0, 1e-12);
        accepted = true;
      } else {
        damping *= 10.0;
        if (damping > options.max_damping) {
          result.converged = result.residual <= options.tolerance;
          result.reason = describe(result.converged ? "converged"
                                                    : "stalled (no step lowers "
                                                      "the residual)",
                                   result.iterations, result.residual);
          return result;
        }
      }
    }
  }
  result.converged = result.residual <= options.tolerance;
  result.reason = describe(result.converged ? "converged" : "ran out of iterations",
                           result.iterations, result.residual);
  return result;
}

}  // namespace proofline::agents::mujoco_path
