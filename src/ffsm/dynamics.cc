#include "src/ffsm/dynamics.h"

#include <Eigen/Cholesky>

#include "src/ffsm/kinematics.h"

namespace proofline::ffsm {
namespace {

// Spatial inertia (linear-first) of a body about the reference point, world axes:
//   [[m I, −m[c]×], [m[c]×, I_c − m[c]×[c]×]], c the CoM relative to the point.
Matrix6 spatial_inertia(double mass, const Vector3& c, const Matrix3& inertia_about_com) {
  const Matrix3 cx = skew(c);
  Matrix6 s;
  s.topLeftCorner<3, 3>() = mass * Matrix3::Identity();
  s.topRightCorner<3, 3>() = -mass * cx;
  s.bottomLeftCorner<3, 3>() = mass * cx;
  s.bottomRightCorner<3, 3>() = inertia_about_com - mass * cx * cx;
  return s;
}

}  // namespace

const MassMatrix& mass_matrix(const Model& model, Data& data) {
  // Composite-rigid-body algorithm about the base origin p_tb, world axes, so that a
  // base far from the world origin loses no precision.
  const int n = model.joints();
  const Vector3& p_tb = data.base_pose.translation;
  const Matrix3& r_tb = data.base_pose.rotation;
  std::array<Matrix6, kMaxJoints> composite;  // links j..n
  Matrix6 accumulated = Matrix6::Zero();
  for (int j = n - 1; j >= 0; --j) {
    const Matrix3& r = data.link_pose[j].rotation;
    accumulated += spatial_inertia(model.link[j].mass, data.link_com[j] - p_tb,
                                   r * model.link[j].inertia * r.transpose());
    composite[j] = accumulated;
  }
  const Matrix6 whole = accumulated + spatial_inertia(model.base.mass, data.base_com - p_tb,
                                                      r_tb * model.base.inertia * r_tb.transpose());

  // Motion subspaces at p_tb: a hinge is ω = a about its anchor o, so v(p_tb) = a × (p_tb − o);
  // the base dofs are R_tb's columns, translation then rotation about p_tb.
  Matrix6 base_subspace = Matrix6::Zero();
  base_subspace.topLeftCorner<3, 3>() = r_tb;
  base_subspace.bottomRightCorner<3, 3>() = r_tb;
  ArmJacobian joint_subspace(6, n);
  for (int j = 0; j < n; ++j) {
    joint_subspace.col(j).head<3>() = data.axis[j].cross(p_tb - data.link_pose[j].translation);
    joint_subspace.col(j).tail<3>() = data.axis[j];
  }

  MassMatrix& m = data.M;
  m.resize(6 + n, 6 + n);
  m.topLeftCorner<6, 6>() = base_subspace.transpose() * whole * base_subspace;
  for (int j = 0; j < n; ++j) {
    // Force that the subtree j..n, moving with joint j alone, exerts on each ancestor.
    const Vector6 momentum = composite[j] * joint_subspace.col(j);
    m.block<6, 1>(0, 6 + j) = base_subspace.transpose() * momentum;
    for (int i = 0; i <= j; ++i) m(6 + i, 6 + j) = joint_subspace.col(i).dot(momentum);
  }
  m.bottomLeftCorner(n, 6) = m.topRightCorner(6, n).transpose();
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) m(6 + i, 6 + j) = m(6 + j, 6 + i);
  }
  return m;
}

const ArmJacobian& generalized_jacobian(const Model& model, Data& data) {
  const int n = model.joints();
  const Matrix6 h_b = data.M.topLeftCorner<6, 6>();
  const ArmJacobian h_bm = data.M.topRightCorner(6, n);
  const Matrix6 j_b = frame_base_jacobian(model, data, ReferenceFrame::LOCAL);
  const ArmJacobian j_m = frame_jacobian(model, data, ReferenceFrame::LOCAL);
  data.J_star = j_m - j_b * Eigen::LLT<Matrix6>(h_b).solve(h_bm);
  return data.J_star;
}

}  // namespace proofline::ffsm
