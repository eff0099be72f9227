#pragma once
// The chain algorithms of kinematics.h and free_flyer.h as templates on the joint
// count N: N = 6 gives compile-time 6×6 Jacobians whose loops unroll (the common arm,
// as fast as the fixed-six-joint code it replaced; bench/ffsm), N = Eigen::Dynamic
// serves every other n ≤ kMaxJoints. Internal to src/ffsm: callers use the free
// functions of kinematics.h, free_flyer.h and conditioning.h, which dispatch on
// model.joints().

#include <cmath>

#include "src/ffsm/data.h"
#include "src/ffsm/model.h"

namespace proofline::ffsm::kernels {

template <int N>
inline constexpr int kMaxColumns = N == Eigen::Dynamic ? kMaxJoints : N;
template <int N>
using Arm = Eigen::Matrix<double, 6, N, 0, 6, kMaxColumns<N>>;  ///< 6×n
template <int N>
using Com = Eigen::Matrix<double, 3, N, 0, 3, kMaxColumns<N>>;  ///< 3×n

template <int N>
int joint_count(const Model& model) {
  if constexpr (N == Eigen::Dynamic) {
    return model.joints();
  } else {
    return N;
  }
}

// Rodrigues: R = c·I + s·[a]× + (1 − c)·a aᵀ, for a unit axis a.
inline Matrix3 hinge_rotation(const Vector3& a, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double t = 1.0 - c;
  Matrix3 r;
  r << c + t * a.x() * a.x(), t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), c + t * a.y() * a.y(), t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), c + t * a.z() * a.z();
  return r;
}

/// kinematics.h's set_hinge_factor. \pre 0 ≤ joint < model.joints().
inline void hinge_factor(const Model& model, int joint, double angle, Matrix3& rotation,
                         Vector3& axis) {
  const Matrix3& r_p = model.joint_placement[joint].rotation;
  rotation = r_p * hinge_rotation(model.joint_axis[joint], angle);
  axis = r_p * model.joint_axis[joint];
}

/// place_links from the hinge factors (kinematics.h's HingeFactors) of q.
/// \pre rotation[i] and axis[i] are hinge_factor(model, i, q[i]) for every joint i.
template <int N>
void place_links_from(const Model& model, Data& data, const Pose& base_pose, const JointVector& q,
                      const Matrix3* rotation, const Vector3* axis) {
  const int n = joint_count<N>(model);
  data.base_pose = base_pose;
  data.q = q;
  data.base_com = base_pose.act(model.base.com);
  Pose x = base_pose;
  for (int i = 0; i < n; ++i) {
    x.translation += x.rotation * model.joint_placement[i].translation;
    data.axis[i] = x.rotation * axis[i];
    x.rotation = x.rotation * rotation[i];
    data.link_pose[i] = x;
    data.link_com[i] = x.act(model.link[i].com);
  }
  data.frame_pose = x * model.frame_placement;
}

/// forward_kinematics without the size check. \pre q.size() == joint_count<N>(model).
/// The hinge factors do not depend on one another: computed first, they leave one 3×3
/// product a joint on the chain from the base to the tip (this function's time is that
/// chain).
template <int N>
void place_links(const Model& model, Data& data, const Pose& base_pose, const JointVector& q) {
  Matrix3 rotation[kMaxColumns<N>];
  Vector3 axis[kMaxColumns<N>];
  for (int i = 0; i < joint_count<N>(model); ++i)
    hinge_factor(model, i, q[i], rotation[i], axis[i]);
  place_links_from<N>(model, data, base_pose, q, rotation, axis);
}

/// center_of_mass. \pre place_links ran.
template <int N>
void place_masses(const Model& model, Data& data) {
  double mass = 0.0;
  Vector3 moment = Vector3::Zero();  // Σ m·c over the subtree, in T
  for (int i = joint_count<N>(model) - 1; i >= 0; --i) {
    mass += model.link[i].mass;
    moment += model.link[i].mass * data.link_com[i];
    data.subtree_mass[i] = mass;
    data.subtree_com[i] = mass > 0.0 ? Vector3(moment / mass) : data.link_pose[i].translation;
  }
  data.total_mass = mass + model.base.mass;
  data.com = (moment + model.base.mass * data.base_com) / data.total_mass;
}

/// Jv_bar (base frame): turning joint j moves the CoM of links j..n rigidly about
/// joint j's axis. \pre place_masses ran.
template <int N>
void com_jacobian_into(const Model& model, const Data& data, Com<N>& jv_bar) {
  const int n = joint_count<N>(model);
  const Matrix3 r_bt = data.base_pose.rotation.transpose();
  jv_bar.resize(3, n);
  for (int j = 0; j < n; ++j) {
    const Vector3 lever = data.subtree_com[j] - data.link_pose[j].translation;
    jv_bar.col(j) = r_bt * (data.axis[j].cross(lever) * (data.subtree_mass[j] / data.total_mass));
  }
}

/// J_nu_e (LOCAL: velocity of the frame origin and angular velocity, camera axes) and
/// J⊕ = J_nu_e − [R_eb; 0]·Jv_bar. \pre place_links ran; jv_bar from com_jacobian_into.
template <int N>
void arm_jacobians_into(const Model& model, const Data& data, const Com<N>& jv_bar, Arm<N>& j,
                        Arm<N>& j_plus) {
  const int n = joint_count<N>(model);
  const Vector3& p_te = data.frame_pose.translation;
  const Matrix3 r_et = data.frame_pose.rotation.transpose();
  const Matrix3 r_eb = r_et * data.base_pose.rotation;
  j.resize(6, n);
  j_plus.resize(6, n);
  for (int c = 0; c < n; ++c) {
    const Vector3& axis = data.axis[c];
    const Vector3 linear = r_et * axis.cross(p_te - data.link_pose[c].translation);
    j.col(c).template head<3>() = linear;
    j.col(c).template tail<3>() = r_et * axis;
    j_plus.col(c).template head<3>() = linear - r_eb * jv_bar.col(c);
    j_plus.col(c).template tail<3>() = j.col(c).template tail<3>();
  }
}

}  // namespace proofline::ffsm::kernels
