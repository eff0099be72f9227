#pragma once
// The preallocated workspace of the ffsm algorithms (Pinocchio's Data). One Data
// per thread; every algorithm writes its results here and allocates nothing, so a
// sweep reuses one Data for millions of evaluations.
//
// Which algorithm fills which field is stated beside it; a field is meaningful
// only after that algorithm ran on the current configuration.

#include <array>

#include "src/ffsm/model.h"
#include "src/ffsm/spatial.h"

namespace proofline::ffsm {

using Matrix12 = Eigen::Matrix<double, 12, 12>;

/// Per-link arrays hold kMaxJoints entries of which the first n (the model's) are used;
/// the matrices take their sizes from the model when an algorithm fills them.
struct Data {
  // forward_kinematics
  Pose base_pose;                            ///< base in the world/target frame T
  JointVector q;                             ///< joint angles (rad)
  std::array<Pose, kMaxJoints> link_pose;    ///< link i+1 frame in T
  std::array<Vector3, kMaxJoints> axis;      ///< joint i+1 unit axis, T axes
  Pose frame_pose;                           ///< camera frame in T (R_te, p_te)
  Vector3 base_com = Vector3::Zero();        ///< base CoM in T
  std::array<Vector3, kMaxJoints> link_com;  ///< link i+1 CoM in T

  // center_of_mass
  double total_mass = 0.0;                        ///< m (kg), base included
  Vector3 com = Vector3::Zero();                  ///< whole-system CoM p_tc in T
  std::array<double, kMaxJoints> subtree_mass{};  ///< mass of links i+1..n (kg)
  std::array<Vector3, kMaxJoints> subtree_com;    ///< CoM of links i+1..n in T

  // com_jacobian
  ComJacobian Jv_bar;  ///< ∂p_bc/∂q, base frame (3×n)

  // circumcentroidal_jacobian
  ArmJacobian J;       ///< J_nu_e, camera frame (LOCAL), 6×n
  ArmJacobian J_plus;  ///< J⊕ = J_nu_e − [R_eb; 0]·Jv_bar, 6×n

  // gamma / gamma_inverse
  Gamma gamma;                            ///< Γ, 12×(6+n)
  Matrix12 gamma_inv = Matrix12::Zero();  ///< Γ⁻¹ for n = 6 (valid when gamma_inverse succeeded)

  // mass_matrix / generalized_jacobian
  MassMatrix M;        ///< (6+n)² inertia, free-flyer LOCAL
  ArmJacobian J_star;  ///< Umetani–Yoshida J*, camera frame
};

}  // namespace proofline::ffsm
