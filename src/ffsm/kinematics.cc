#include "src/ffsm/kinematics.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace proofline::ffsm {
namespace {

// Rodrigues: R = c·I + s·[a]× + (1 − c)·a aᵀ, for a unit axis a.
Matrix3 hinge_rotation(const Vector3& a, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double t = 1.0 - c;
  Matrix3 r;
  r << c + t * a.x() * a.x(), t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), c + t * a.y() * a.y(), t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), c + t * a.z() * a.z();
  return r;
}

}  // namespace

void forward_kinematics(const Model& model, Data& data, const Pose& base_pose,
                        const JointVector& q) {
  const int n = model.joints();
  if (q.size() != n) {
    throw std::invalid_argument("expected " + std::to_string(n) + " joint angles, got " +
                                std::to_string(q.size()));
  }
  data.base_pose = base_pose;
  data.q = q;
  data.base_com = base_pose.act(model.base.com);
  Pose x = base_pose;
  for (int i = 0; i < n; ++i) {
    x = x * model.joint_placement[i];
    data.axis[i] = x.rotation * model.joint_axis[i];
    x.rotation = x.rotation * hinge_rotation(model.joint_axis[i], q[i]);
    data.link_pose[i] = x;
    data.link_com[i] = x.act(model.link[i].com);
  }
  data.frame_pose = x * model.frame_placement;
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
  double mass = 0.0;
  Vector3 moment = Vector3::Zero();  // Σ m·c over the subtree, in T
  for (int i = model.joints() - 1; i >= 0; --i) {
    mass += model.link[i].mass;
    moment += model.link[i].mass * data.link_com[i];
    data.subtree_mass[i] = mass;
    data.subtree_com[i] = mass > 0.0 ? Vector3(moment / mass) : data.link_pose[i].translation;
  }
  data.total_mass = mass + model.base.mass;
  data.com = (moment + model.base.mass * data.base_com) / data.total_mass;
  return data.com;
}

const ComJacobian& com_jacobian(const Model& model, Data& data) {
  // Turning joint j moves the CoM of links j..n rigidly about joint j's axis.
  const int n = model.joints();
  const Matrix3 r_bt = data.base_pose.rotation.transpose();
  data.Jv_bar.resize(3, n);
  for (int j = 0; j < n; ++j) {
    const Vector3 lever = data.subtree_com[j] - data.link_pose[j].translation;
    data.Jv_bar.col(j) =
        r_bt * (data.axis[j].cross(lever) * (data.subtree_mass[j] / data.total_mass));
  }
  return data.Jv_bar;
}

}  // namespace proofline::ffsm
