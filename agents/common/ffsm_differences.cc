#include "agents/common/ffsm_differences.h"

#include <Eigen/SVD>
#include <limits>

#include "agents/common/ffsm_path.h"
#include "src/ffsm/kinematics.h"

namespace proofline::agents::ffsm_path {
namespace {

constexpr double kStep = 1e-6;  ///< rad: truncation ~1e-12, rounding ~1e-10 in J

struct Placement {
  Eigen::Matrix3d rotation;  ///< R_te
  Eigen::Vector3d position;  ///< p_te
  Eigen::Vector3d com;       ///< p_tc
};

Placement place(const ffsm::Model& model, ffsm::Data& data, const ffsm::JointVector& q) {
  ffsm::forward_kinematics(model, data, ffsm::Pose::identity(), q);
  const Eigen::Vector3d com = ffsm::center_of_mass(model, data);
  return {data.frame_pose.rotation, data.frame_pose.translation, com};
}

Eigen::Matrix3d cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

double smallest(const Eigen::MatrixXd& a) {
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(a);
  return svd.singularValues().minCoeff();
}

}  // namespace

DifferenceSigmas difference_sigmas(const ffsm::Model& model, const ffsm::JointVector& q) {
  const int n = model.joints();
  ffsm::Data data;
  const Placement at = place(model, data, q);
  const Eigen::Matrix3d r_et = at.rotation.transpose();
  Eigen::MatrixXd j(6, n), jv(3, n);
  for (int i = 0; i < n; ++i) {
    ffsm::JointVector plus = q, minus = q;
    plus[i] += kStep;
    minus[i] -= kStep;
    const Placement p = place(model, data, plus);
    const Placement m = place(model, data, minus);
    const Eigen::Matrix3d dr = r_et * (p.rotation - m.rotation) / (2 * kStep);
    j.col(i).head<3>() = r_et * (p.position - m.position) / (2 * kStep);
    j.col(i).tail<3>() =
        0.5 * Eigen::Vector3d(dr(2, 1) - dr(1, 2), dr(0, 2) - dr(2, 0), dr(1, 0) - dr(0, 1));
    jv.col(i) = (p.com - m.com) / (2 * kStep);
  }
  Eigen::MatrixXd j_plus = j;
  j_plus.topRows(3) -= r_et * jv;
  const Eigen::Vector3d p_ec = r_et * (at.com - at.position);
  Eigen::MatrixXd gamma = Eigen::MatrixXd::Zero(12, 6 + n);
  gamma.block(0, 0, 3, 3).setIdentity();
  gamma.block(0, 3, 3, 3) = -cross(at.com);
  gamma.block(0, 6, 3, n) = jv;
  gamma.block(3, 3, 3, 3).setIdentity();
  gamma.block(6, 3, 3, 3) = cross(p_ec) * r_et;
  gamma.block(9, 3, 3, 3) = r_et;
  gamma.block(6, 6, 6, n) = j_plus;
  return {smallest(j), smallest(j_plus), smallest(gamma)};
}

LegMeasurement with_difference_sigmas(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                                      const LegMeasurement& leg) {
  LegMeasurement out;
  for (std::size_t i = 0; i < leg.alpha.size(); ++i) {
    DifferenceSigmas s{std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::quiet_NaN()};
    if (leg.ok[i]) {
      const ffsm::Model scaled = ffsm::scale(model, leg.alpha[i], family.mass_law, family.options);
      s = difference_sigmas(scaled, joint_vector(leg.q[i]));
    }
    out.add(leg.alpha[i], leg.ok[i], leg.note[i], leg.q[i], leg.abs_sin_theta3[i], s.sigma_J,
            s.sigma_plus, s.sigma_gamma);
  }
  return out;
}

}  // namespace proofline::agents::ffsm_path
