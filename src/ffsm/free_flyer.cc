#include "src/ffsm/free_flyer.h"

#include <Eigen/LU>
#include <limits>

#include "src/ffsm/chain_kernels.h"

namespace proofline::ffsm {
namespace {

// Below this reciprocal condition number J⊕ counts as singular to working precision.
constexpr double kSingularRcond = 4.0 * std::numeric_limits<double>::epsilon();

}  // namespace

void gamma_inverse_from(const Data& data, const Matrix6& k, Matrix12& inv) {
  const Eigen::Matrix<double, 3, 6> jv_bar = data.Jv_bar;
  const Matrix3& r_tb = data.base_pose.rotation;
  const Vector3 p_bc = r_tb.transpose() * (data.com - data.base_pose.translation);
  const Eigen::Matrix<double, 6, 3> k_g = k * omega_coupling(data);
  inv.setZero();
  inv.block<3, 3>(0, 0) = r_tb.transpose();
  inv.block<3, 3>(0, 3) = skew(p_bc) + jv_bar * k_g;
  inv.block<3, 6>(0, 6) = -jv_bar * k;
  inv.block<3, 3>(3, 3).setIdentity();
  inv.block<6, 3>(6, 3) = -k_g;
  inv.block<6, 6>(6, 6) = k;
}

Eigen::Matrix<double, 6, 3> omega_coupling(const Data& data) {
  const Matrix3 r_et = data.frame_pose.rotation.transpose();
  const Matrix3 r_eb = r_et * data.base_pose.rotation;
  const Vector3 p_ec = r_et * (data.com - data.frame_pose.translation);
  Eigen::Matrix<double, 6, 3> g;
  g.topRows<3>() = skew(p_ec) * r_eb;
  g.bottomRows<3>() = r_eb;
  return g;
}

const ArmJacobian& circumcentroidal_jacobian(const Model& model, Data& data) {
  kernels::arm_jacobians_into<Eigen::Dynamic>(model, data, data.Jv_bar, data.J, data.J_plus);
  return data.J_plus;
}

const Gamma& gamma(const Model& model, Data& data) {
  const int n = model.joints();
  const Matrix3& r_tb = data.base_pose.rotation;
  const Vector3 p_bc = r_tb.transpose() * (data.com - data.base_pose.translation);
  Gamma& g = data.gamma;
  g.setZero(12, 6 + n);
  g.block<3, 3>(0, 0) = r_tb;
  g.block<3, 3>(0, 3) = -r_tb * skew(p_bc);
  g.block(0, 6, 3, n) = r_tb * data.Jv_bar;
  g.block<3, 3>(3, 3).setIdentity();
  g.block<6, 3>(6, 3) = omega_coupling(data);
  g.block(6, 6, 6, n) = data.J_plus;
  return g;
}

bool gamma_inverse(const Model& model, Data& data) {
  if (model.joints() != 6) return false;
  const Eigen::PartialPivLU<Matrix6> lu(Matrix6(data.J_plus));
  if (!(lu.rcond() >= kSingularRcond)) return false;
  const Matrix6 k = lu.inverse();  // J⊕⁻¹
  if (!k.allFinite()) return false;
  gamma_inverse_from(data, k, data.gamma_inv);
  return true;
}

}  // namespace proofline::ffsm
