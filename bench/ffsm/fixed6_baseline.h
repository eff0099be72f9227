#pragma once
// The fixed-six-joint ffsm pipeline as it was before the chain length became a
// model parameter (commit 87959ef): compile-time 6×6 Jacobians, 12×12 Γ, std::array
// links. Kept only as the benchmark's baseline, so that "n = 6 is no slower" is
// measured against the old code in the same binary. Not used by the project.

#include <array>

#include "src/ffsm/model.h"
#include "src/ffsm/spatial.h"

namespace proofline::ffsm::fixed6 {

using Vector6j = Eigen::Matrix<double, 6, 1>;
using Matrix3x6 = Eigen::Matrix<double, 3, 6>;
using Matrix12 = Eigen::Matrix<double, 12, 12>;

struct Model6 {
  LinkInertia base;
  std::array<Pose, 6> joint_placement;
  std::array<Vector3, 6> joint_axis;
  std::array<LinkInertia, 6> link;
  Pose frame_placement;
};

struct Data6 {
  Pose base_pose;
  std::array<Pose, 6> link_pose;
  std::array<Vector3, 6> axis;
  Pose frame_pose;
  Vector3 base_com = Vector3::Zero();
  std::array<Vector3, 6> link_com;
  double total_mass = 0.0;
  Vector3 com = Vector3::Zero();
  std::array<double, 6> subtree_mass{};
  std::array<Vector3, 6> subtree_com;
  Matrix3x6 Jv_bar = Matrix3x6::Zero();
  Matrix6 J = Matrix6::Zero();
  Matrix6 J_plus = Matrix6::Zero();
};

struct Minima {
  double J = 0.0, J_plus = 0.0, gamma = 0.0;
};

/// Today's σ_min kernels (src/ffsm/sigma_min.h's contracts), frozen in fixed6_sigma_min.cc.
double sigma_min(const Matrix6& a);
double sigma_min_from_inverse(const Matrix6& a_inverse);
double sigma_min_from_inverse(const Matrix12& a_inverse);
bool invert(const Matrix6& a, Matrix6& inverse);

/// The six-joint model's fields copied into the old fixed-size layout.
Model6 to_fixed6(const Model& model);

/// The old evaluate_sigma_min: pipeline, fast σ_min of J, closed-form Γ⁻¹.
Minima evaluate_sigma_min(const Model6& model, Data6& data, const Pose& base_pose,
                          const Vector6j& q);

/// The old evaluate_conditioning's SVD part (J, J⊕, Γ by Jacobi SVD); returns the minima.
Minima evaluate_svd(const Model6& model, Data6& data, const Pose& base_pose, const Vector6j& q);

}  // namespace proofline::ffsm::fixed6
