#pragma once
// The independent computing path, step 4: its own inverse kinematics of the camera
// pose — damped least squares (Levenberg–Marquardt damping control) on MuJoCo's
// camera Jacobian (mujoco_arm.h). Nothing here uses src/ffsm.
//
// Residual e = (R_eᵀ(p* − p_e), log(R_eᵀ R*)) (m, rad) in the camera frame, the frame
// of the LOCAL Jacobian J; step (JᵀJ + λI)·δq = Jᵀe, accepted when ‖e‖ falls (then
// λ /= 10), rejected otherwise (λ *= 10).

#include <string>

#include "agents/common/mujoco_arm.h"

namespace proofline::agents::mujoco_path {

struct DlsOptions {
  int max_iterations = 200;
  double tolerance = 1e-12;  ///< converged when ‖e‖ ≤ this
  double initial_damping = 1e-3;
  double max_damping = 1e10;  ///< give up when λ exceeds this (no step helps)
};

struct DlsResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  ///< ‖e‖ at q
  JointAngles q{};        ///< best configuration found (rad)
  std::string reason;     ///< one line: why it stopped
};

/// Solves camera_pose(q) = target (base frame) from `seed`. Never throws for an
/// unreachable target: the result says so.
DlsResult solve_camera_pose(MujocoArm& arm, const CameraPose& target, const JointAngles& seed,
                            const DlsOptions& options = {});

}  // namespace proofline::agents::mujoco_path
