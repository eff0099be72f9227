#pragma once
// The free-floating system on the MuJoCo path (base unactuated, momentum conserved):
// the Umetani–Yoshida generalized Jacobian from MuJoCo's mass matrix, and a
// simulation that checks it. Nothing here uses src/ffsm.
//
//   J* = J_m − J_b H_b⁻¹ H_bm   (camera frame, LOCAL; 6×6)
// with H = mj_fullM (MuJoCo's qvel: the free joint's world-axes linear and body-axes
// angular velocity, then the hinges), J_b and J_m the free-joint and hinge columns of
// the LOCAL camera Jacobian (mj_jacSite rotated by R_teᵀ). J* does not depend on the
// base's velocity coordinates: under ν_b = T u, J_b H_b⁻¹ H_bm is unchanged.

#include <Eigen/Core>
#include <string>

#include "agents/common/mujoco_arm.h"

namespace proofline::agents::mujoco_path {

/// Puts `d` (of `arm`'s model or a copy) at joint angles q, base at the identity, at rest.
void place_at_rest(const MujocoArm& arm, mjData& d, const JointAngles& q);

/// J* at the state already in `data` (any base pose): runs mj_kinematics, mj_comPos,
/// mj_crb on it. `arm` supplies the model and the indices.
Matrix6 generalized_jacobian_of_state(const MujocoArm& arm, mjData& data);

/// A copy of `arm`'s model set up for free-floating simulation: zero gravity, no
/// contacts, constraints or actuators, RK4 with time step `dt` (s).
MjModelPtr free_floating_model(const MujocoArm& arm, double dt);

/// The outcome of one simulation (free_floating_simulation).
struct FreeFloatingSimulation {
  double relative_error = 0.0;  ///< ‖twist − J*·q̇‖ / ‖J*·q̇‖ at the end
  double momentum = 0.0;        ///< ‖base rows of H·qvel‖ at the end (should be ≈ 0)
  double joint_speed = 0.0;     ///< ‖q̇‖ reached (rad/s)
  int steps = 0;
};

/// From rest at joint angles q (base at the identity), with zero gravity, no
/// contacts and the base free, drives the hinges for `steps` RK4 steps of `dt` with
/// the constant hinge torque that gives them the acceleration qdot/(steps·dt) at the
/// start (no force on the base), then compares the camera twist MuJoCo reports
/// (mj_objectVelocity, LOCAL) with J*·q̇ at the reached state. A physical check of J*:
/// it fails when J* is not the map from joint rates to the end-effector twist under
/// momentum conservation.
FreeFloatingSimulation free_floating_simulation(const MujocoArm& arm, const JointAngles& q,
                                                const JointAngles& qdot, int steps = 100,
                                                double dt = 1e-4);

}  // namespace proofline::agents::mujoco_path
