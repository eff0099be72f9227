#pragma once
// Forward kinematics, frame Jacobians and the centre of mass of the free flyer.
//
// Configuration: the base pose (R_tb, p_tb) in the world/target frame T and the
// joint angles q (rad, dim n = model.joints()). Algorithms run in order: forward_kinematics,
// then any of frame_jacobian / center_of_mass, then com_jacobian. Each states what
// it needs; none allocates.

#include <array>

#include "src/ffsm/data.h"
#include "src/ffsm/model.h"

namespace proofline::ffsm {

/// Places every link, the camera frame and every link CoM in T.
/// \param[in] base_pose R_tb, p_tb (rotation must be orthonormal).
/// \param[in] q The joint angles (dim n, rad), MuJoCo qpos of the hinges.
/// \throws std::invalid_argument when q does not have n entries.
/// Fills data.base_pose, q, link_pose, axis, frame_pose, base_com, link_com.
void forward_kinematics(const Model& model, Data& data, const Pose& base_pose,
                        const JointVector& q);

/// The factors of forward kinematics that depend on one joint angle alone: for hinge i,
/// link i's rotation in link i−1, R_pᵢ·Rot(aᵢ, qᵢ) (R_pᵢ from joint_placement), and its
/// axis there, R_pᵢ·aᵢ. Evaluations that share most angles (a map's cells) compute
/// each once and hand them in (conditioning.h's evaluate_sigma_min_quad): the same
/// numbers, bit for bit, as forward_kinematics computing them itself.
struct HingeFactors {
  std::array<Matrix3, kMaxJoints> rotation;
  std::array<Vector3, kMaxJoints> axis;
};

/// Sets `joint`'s factors at `angle` (rad). \pre 0 ≤ joint < model.joints().
void set_hinge_factor(const Model& model, int joint, double angle, HingeFactors& factors);

/// The camera-frame Jacobian with respect to the joints (base held still).
/// \pre forward_kinematics ran.
/// \return 6×n, rows (v, ω) in `frame` (see ReferenceFrame); LOCAL is the journal's J.
ArmJacobian frame_jacobian(const Model& model, const Data& data, ReferenceFrame frame);

/// The Jacobian of the camera twist with respect to the base twist (v_b, ω_b)
/// (base frame, Pinocchio free-flyer LOCAL), joints held still.
/// \pre forward_kinematics ran. \return 6×6, rows (v, ω) in `frame`.
Matrix6 frame_base_jacobian(const Model& model, const Data& data, ReferenceFrame frame);

/// Whole-system centre of mass. \pre forward_kinematics ran.
/// Fills data.total_mass, com, subtree_mass, subtree_com. \return data.com (in T).
const Vector3& center_of_mass(const Model& model, Data& data);

/// Jv_bar: the Jacobian of the whole-system CoM with respect to the joints,
/// expressed in the base frame (base held still), 3×n. Equals M[0:3, 6:]/m.
/// \pre center_of_mass ran. Fills data.Jv_bar.
const ComJacobian& com_jacobian(const Model& model, Data& data);

}  // namespace proofline::ffsm
