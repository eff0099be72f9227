#include "bench/ffsm/fixed6_baseline.h"

#include <Eigen/SVD>
#include <cmath>

namespace proofline::ffsm::fixed6 {
namespace {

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

void pipeline(const Model6& model, Data6& data, const Pose& base_pose, const Vector6j& q) {
  data.base_pose = base_pose;
  data.base_com = base_pose.act(model.base.com);
  Pose x = base_pose;
  for (int i = 0; i < 6; ++i) {
    x = x * model.joint_placement[i];
    data.axis[i] = x.rotation * model.joint_axis[i];
    x.rotation = x.rotation * hinge_rotation(model.joint_axis[i], q[i]);
    data.link_pose[i] = x;
    data.link_com[i] = x.act(model.link[i].com);
  }
  data.frame_pose = x * model.frame_placement;

  double mass = 0.0;
  Vector3 moment = Vector3::Zero();
  for (int i = 5; i >= 0; --i) {
    mass += model.link[i].mass;
    moment += model.link[i].mass * data.link_com[i];
    data.subtree_mass[i] = mass;
    data.subtree_com[i] = mass > 0.0 ? Vector3(moment / mass) : data.link_pose[i].translation;
  }
  data.total_mass = mass + model.base.mass;
  data.com = (moment + model.base.mass * data.base_com) / data.total_mass;

  const Matrix3 r_bt = data.base_pose.rotation.transpose();
  for (int j = 0; j < 6; ++j) {
    const Vector3 lever = data.subtree_com[j] - data.link_pose[j].translation;
    data.Jv_bar.col(j) =
        r_bt * (data.axis[j].cross(lever) * (data.subtree_mass[j] / data.total_mass));
  }

  Matrix6 jacobian;
  const Vector3& p_te = data.frame_pose.translation;
  for (int j = 0; j < 6; ++j) {
    jacobian.col(j).head<3>() = data.axis[j].cross(p_te - data.link_pose[j].translation);
    jacobian.col(j).tail<3>() = data.axis[j];
  }
  const Matrix3 r_et = data.frame_pose.rotation.transpose();
  data.J.topRows<3>() = r_et * jacobian.topRows<3>();
  data.J.bottomRows<3>() = r_et * jacobian.bottomRows<3>();
  const Matrix3 r_eb = r_et * data.base_pose.rotation;
  data.J_plus = data.J;
  data.J_plus.topRows<3>() -= r_eb * data.Jv_bar;
}

Eigen::Matrix<double, 6, 3> omega_coupling(const Data6& data) {
  const Matrix3 r_et = data.frame_pose.rotation.transpose();
  const Matrix3 r_eb = r_et * data.base_pose.rotation;
  const Vector3 p_ec = r_et * (data.com - data.frame_pose.translation);
  Eigen::Matrix<double, 6, 3> g;
  g.topRows<3>() = skew(p_ec) * r_eb;
  g.bottomRows<3>() = r_eb;
  return g;
}

}  // namespace

Model6 to_fixed6(const Model& model) {
  Model6 m;
  m.base = model.base;
  for (int i = 0; i < 6; ++i) {
    m.joint_placement[i] = model.joint_placement[i];
    m.joint_axis[i] = model.joint_axis[i];
    m.link[i] = model.link[i];
  }
  m.frame_placement = model.frame_placement;
  return m;
}

Minima evaluate_sigma_min(const Model6& model, Data6& data, const Pose& base_pose,
                          const Vector6j& q) {
  pipeline(model, data, base_pose, q);
  Minima s;
  s.J = sigma_min(data.J);
  Matrix6 k;
  if (!invert(data.J_plus, k)) return s;
  s.J_plus = sigma_min_from_inverse(k);
  const Matrix3& r_tb = data.base_pose.rotation;
  const Vector3 p_bc = r_tb.transpose() * (data.com - data.base_pose.translation);
  const Eigen::Matrix<double, 6, 3> k_g = k * omega_coupling(data);
  Matrix12 inv;
  inv.setZero();
  inv.block<3, 3>(0, 0).setIdentity();
  inv.block<3, 3>(0, 3) = skew(p_bc) + data.Jv_bar * k_g;
  inv.block<3, 6>(0, 6) = -data.Jv_bar * k;
  inv.block<3, 3>(3, 3).setIdentity();
  inv.block<6, 3>(6, 3) = -k_g;
  inv.block<6, 6>(6, 6) = k;
  s.gamma = sigma_min_from_inverse(inv);
  return s;
}

Minima evaluate_svd(const Model6& model, Data6& data, const Pose& base_pose, const Vector6j& q) {
  pipeline(model, data, base_pose, q);
  const Matrix3& r_tb = data.base_pose.rotation;
  const Vector3 p_bc = r_tb.transpose() * (data.com - data.base_pose.translation);
  Matrix12 g = Matrix12::Zero();
  g.block<3, 3>(0, 0) = r_tb;
  g.block<3, 3>(0, 3) = -r_tb * skew(p_bc);
  g.block<3, 6>(0, 6) = r_tb * data.Jv_bar;
  g.block<3, 3>(3, 3).setIdentity();
  g.block<6, 3>(6, 3) = omega_coupling(data);
  g.block<6, 6>(6, 6) = data.J_plus;
  Minima s;
  s.J = Eigen::JacobiSVD<Matrix6>(data.J).singularValues()(5);
  s.J_plus = Eigen::JacobiSVD<Matrix6>(data.J_plus).singularValues()(5);
  s.gamma = Eigen::JacobiSVD<Matrix12>(g).singularValues()(11);
  return s;
}

}  // namespace proofline::ffsm::fixed6
