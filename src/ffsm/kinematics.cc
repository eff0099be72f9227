#include "src/ffsm/kinematics.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "src/ffsm/chain_kernels.h"

namespace proofline::ffsm {

void forward_kinematics(const Model& model, Data& data, const Pose& base_pose,
                        const JointVector& q) {
  const int n = model.joints();
  if (q.size() != n) {
    throw std::invalid_argument("expected " + std::to_string(n) + " joint angles, got " +
                                std::to_string(q.size()));
  }
  if (n == 6) {
    kernels::place_links<6>(model, data, base_pose, q);
  } else {
    kernels::place_links<Eigen::Dynamic>(model, data, base_pose, q);
  }
}

void set_hinge_factor(const Model& model, int joint, double angle, HingeFactors& factors) {
  kernels::hinge_factor(model, joint, angle, factors.rotation[joint], factors.axis[joint]);
}

ArmJacobian frame_jacobian(const Model& model, const Data& data, ReferenceFrame frame) {
  const int n = model.joints();
  ArmJacobian jacobian(6, n);
  const Vector3& p_te = data.frame_pose.translation;
  // Angular velocity `axis` about the line through `anchor`; the linear part is the
  // velocity of the frame origin (LOCAL, LOCAL_WORLD_ALIGNED) or of the world origin.
  const Vector3 point = frame == ReferenceFrame::WORLD ? Vector3::Zero() : p_te;
  // Column by column with fixed-size 3-vectors: no n-wide product for any n.
  const Matrix3 r_et = frame == ReferenceFrame::LOCAL
                           ? Matrix3(data.frame_pose.rotation.transpose())
                           : Matrix3::Identity();
  for (int j = 0; j < n; ++j) {
    const Vector3& axis = data.axis[j];
    const Vector3 linear = axis.cross(point - data.link_pose[j].translation);
    if (frame == ReferenceFrame::LOCAL) {
      jacobian.col(j).head<3>() = r_et * linear;
      jacobian.col(j).tail<3>() = r_et * axis;
    } else {
      jacobian.col(j).head<3>() = linear;
      jacobian.col(j).tail<3>() = axis;
    }
  }
  return jacobian;
}

Matrix6 frame_base_jacobian(const Model&, const Data& data, ReferenceFrame frame) {
  const Matrix3& r_tb = data.base_pose.rotation;
  const Vector3& p_tb = data.base_pose.translation;
  const Vector3 point =
      frame == ReferenceFrame::WORLD ? Vector3::Zero() : data.frame_pose.translation;
  Matrix6 jacobian;
  // v(point) = R_tb v_b + (R_tb ω_b) × (point − p_tb); ω = R_tb ω_b.
  jacobian.topLeftCorner<3, 3>() = r_tb;
  jacobian.topRightCorner<3, 3>() = -skew(point - p_tb) * r_tb;
  jacobian.bottomLeftCorner<3, 3>().setZero();
  jacobian.bottomRightCorner<3, 3>() = r_tb;
  if (frame == ReferenceFrame::LOCAL) {
    const Matrix3 r_et = data.frame_pose.rotation.transpose();
    jacobian.topRows<3>() = r_et * jacobian.topRows<3>();
    jacobian.bottomRows<3>() = r_et * jacobian.bottomRows<3>();
  }
  return jacobian;
}

const Vector3& center_of_mass(const Model& model, Data& data) {
  kernels::place_masses<Eigen::Dynamic>(model, data);
  return data.com;
}

const ComJacobian& com_jacobian(const Model& model, Data& data) {
  kernels::com_jacobian_into<Eigen::Dynamic>(model, data, data.Jv_bar);
  return data.Jv_bar;
}

}  // namespace proofline::ffsm
