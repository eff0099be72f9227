#include "src/ffsm/conditioning.h"

#include <Eigen/SVD>
#include <cmath>

#include "src/ffsm/dynamics.h"
#include "src/ffsm/free_flyer.h"
#include "src/ffsm/kinematics.h"

namespace proofline::ffsm {
namespace {

void run_pipeline(const Model& model, Data& data, const Pose& base_pose, const JointVector& q) {
  forward_kinematics(model, data, base_pose, q);
  center_of_mass(model, data);
  com_jacobian(model, data);
  circumcentroidal_jacobian(model, data);
}

template <typename Matrix>
SingularValues thin_singular_values(const Matrix& a) {
  return Eigen::JacobiSVD<Matrix>(a).singularValues();
}

double smallest(const SingularValues& s) { return s.size() > 0 ? s(s.size() - 1) : 0.0; }

}  // namespace

SingularValues6 singular_values(const Matrix6& a) {
  return Eigen::JacobiSVD<Matrix6>(a).singularValues();
}

SingularValues12 singular_values(const Matrix12& a) {
  return Eigen::JacobiSVD<Matrix12>(a).singularValues();
}

SingularValues singular_values(const ArmJacobian& a) {
  if (a.cols() == 6) return singular_values(Matrix6(a));
  return thin_singular_values(a);
}

SingularValues singular_values(const Gamma& a) {
  if (a.cols() == 12) return singular_values(Matrix12(a));
  return thin_singular_values(a);
}

Conditioning evaluate_conditioning(const Model& model, Data& data, const Pose& base_pose,
                                   const JointVector& q) {
  run_pipeline(model, data, base_pose, q);
  gamma(model, data);
  Conditioning c;
  c.joints = model.joints();
  if (c.joints == 6) c.det_J = Matrix6(data.J).determinant();
  c.sigma_J = singular_values(data.J);
  c.sigma_J_plus = singular_values(data.J_plus);
  c.sigma_gamma = singular_values(data.gamma);
  c.manipulability = c.sigma_J.prod();
  c.sigma_min_J = smallest(c.sigma_J);
  c.sigma_min_J_plus = smallest(c.sigma_J_plus);
  c.sigma_min_gamma = smallest(c.sigma_gamma);
  mass_matrix(model, data);
  c.sigma_J_star = singular_values(generalized_jacobian(model, data));
  c.sigma_min_J_star = smallest(c.sigma_J_star);
  c.norm_J = c.sigma_J(0);
  c.norm_Jv_bar = Eigen::JacobiSVD<ComJacobian>(data.Jv_bar).singularValues()(0);
  c.total_mass = data.total_mass;
  return c;
}

SigmaMinima evaluate_sigma_min(const Model& model, Data& data, const Pose& base_pose,
                               const JointVector& q) {
  run_pipeline(model, data, base_pose, q);
  SigmaMinima s;
  if (model.joints() != 6) {
    gamma(model, data);
    s.J = smallest(thin_singular_values(data.J));
    s.J_plus = smallest(thin_singular_values(data.J_plus));
    s.gamma = smallest(thin_singular_values(data.gamma));
    return s;
  }
  s.J = sigma_min(Matrix6(data.J));
  Matrix6 k;                                       // J⊕⁻¹
  if (!invert(Matrix6(data.J_plus), k)) return s;  // J⊕ exactly singular: Γ is too
  s.J_plus = sigma_min_from_inverse(k);
  // Γ⁻¹ in closed form (free_flyer.h), times blockdiag(R_tb, I₃, I₆) on the right: an
  // orthogonal factor, so the singular values are Γ⁻¹'s, and the R_tbᵀ block becomes I₃.
  Matrix12 inv;
  gamma_inverse_from(data, k, inv);
  inv.block<3, 3>(0, 0).setIdentity();
  s.gamma = sigma_min_from_inverse(inv);
  return s;
}

SigmaMinima evaluate_sigma_min_with_star(const Model& model, Data& data, const Pose& base_pose,
                                         const JointVector& q) {
  SigmaMinima s = evaluate_sigma_min(model, data, base_pose, q);
  mass_matrix(model, data);
  const ArmJacobian& j_star = generalized_jacobian(model, data);
  s.J_star =
      model.joints() == 6 ? sigma_min(Matrix6(j_star)) : smallest(thin_singular_values(j_star));
  return s;
}

}  // namespace proofline::ffsm
