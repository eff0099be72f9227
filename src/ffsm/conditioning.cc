#include "src/ffsm/conditioning.h"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "src/ffsm/chain_kernels.h"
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

void check_joint_count(const Model& model, const JointVector& q) {
  if (q.size() != model.joints()) {
    throw std::invalid_argument("expected " + std::to_string(model.joints()) +
                                " joint angles, got " + std::to_string(q.size()));
  }
}

// σ_min of a non-square Rows×c matrix (Rows = 6 for the arm Jacobians, 12 for Γ) from
// the triangular factor of a Householder QR: σ(R) = σ(A), and QR is backward stable,
// so σ_min keeps the O(ε·‖A‖) absolute accuracy of an SVD. A wide A (c > Rows, a
// redundant arm) factors Aᵀ into a Rows×Rows R, whose σ_min is sigma_min.h's (R⁻¹ by
// back substitution for Γ); a tall A (c < Rows) factors into a c×c R, small enough
// for Jacobi. Fixed maximum sizes: no allocation.
template <int Rows, int MaxCols>
double thin_sigma_min(const Eigen::Matrix<double, Rows, Eigen::Dynamic, 0, Rows, MaxCols>& a) {
  using Square = Eigen::Matrix<double, Rows, Rows>;
  if (a.cols() > Rows) {
    using Tall = Eigen::Matrix<double, Eigen::Dynamic, Rows, 0, MaxCols, Rows>;
    const Eigen::HouseholderQR<Tall> qr(a.transpose());
    const Square r = qr.matrixQR().template topRows<Rows>().template triangularView<Eigen::Upper>();
    if constexpr (Rows == 6) {
      return sigma_min(r);
    } else {
      Square inverse = Square::Identity();
      r.template triangularView<Eigen::Upper>().solveInPlace(inverse);
      return sigma_min_from_inverse(inverse);
    }
  }
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, Rows, Rows>;
  const Eigen::HouseholderQR<Eigen::Matrix<double, Rows, Eigen::Dynamic, 0, Rows, MaxCols>> qr(a);
  const Small r = qr.matrixQR().topRows(a.cols()).template triangularView<Eigen::Upper>();
  return smallest(Eigen::JacobiSVD<Small>(r).singularValues());
}

// n = 6, first half: the whole pipeline on compile-time 6×6 matrices, for each
// configuration.
// `factors`: null, or q's HingeFactors.
void six_pipeline(const Model& model, Data& data, const Pose& base_pose, const JointVector& q,
                  Matrix6& j, Matrix6& j_plus, Matrix6x3& g,
                  const HingeFactors* factors = nullptr) {
  if (factors) {
    kernels::place_links_from<6>(model, data, base_pose, q, factors->rotation.data(),
                                 factors->axis.data());
  } else {
    kernels::place_links<6>(model, data, base_pose, q);
  }
  kernels::place_masses<6>(model, data);
  kernels::Com<6> jv_bar;
  kernels::com_jacobian_into<6>(model, data, jv_bar);
  kernels::arm_jacobians_into<6>(model, data, jv_bar, j, j_plus);
  data.Jv_bar = jv_bar;
  data.J = j;
  data.J_plus = j_plus;
  g = omega_coupling(data);
}

// Γ⁻¹·blockdiag(R_tb, I₃, Q) from J⊕ = QR: U = R⁻¹ and G' = QᵀG_ωb (sigma_min.h's
// triangular_inverses) in free_flyer.h's closed form, which with J⊕⁻¹ = UQᵀ becomes
//   [[I₃, [p_bc]× − Jv_bar C, −Jv_bar U], [0, I₃, 0], [0, C, U]],  C = −UG'.
// The right factor is orthogonal, so the singular values are Γ⁻¹'s; it turns the
// R_tbᵀ block into I₃ and J⊕⁻¹ into the triangular U.
// What it reads of one configuration's pipeline: Jv_bar and p_bc.
struct GammaInputs {
  Eigen::Matrix<double, 3, 6> jv_bar;
  Vector3 p_bc;
};

GammaInputs gamma_inputs(const Data& data) {
  const Matrix3& r_tb = data.base_pose.rotation;
  return {data.Jv_bar, r_tb.transpose() * (data.com - data.base_pose.translation)};
}

void gamma_inverse_from_qr(const GammaInputs& in, const Matrix6& u, const Matrix6x3& qt_g,
                           Matrix12& x) {
  const Eigen::Matrix<double, 3, 6>& jv_bar = in.jv_bar;
  const Vector3& p_bc = in.p_bc;
  const Matrix6x3 c = -(u * qt_g);
  x.setZero();
  x.block<3, 3>(0, 0).setIdentity();
  x.block<3, 3>(0, 3) = skew(p_bc) - jv_bar * c;
  x.block<3, 6>(0, 6) = -(jv_bar * u);
  x.block<3, 3>(3, 3).setIdentity();
  x.block<6, 3>(6, 3) = c;
  x.block<6, 6>(6, 6) = u;
}

// n = 6, second half: J = Q_J R_J and J⊕ = QR by Householder in two SIMD lanes (with
// QᵀG_ωb), σ_min(J) and σ_min(J⊕) from R_J⁻¹ and R⁻¹ in two lanes, and σ_min(Γ) from
// gamma_inverse_from_qr. An exactly singular J⊕ (zero R_kk) leaves U non-finite,
// which reads as σ_min(J⊕) = σ_min(Γ) = 0.
SigmaMinima sigma_minima_six(const Model& model, Data& data, const Pose& base_pose,
                             const JointVector& q) {
  Matrix6 j, j_plus, u_j, u;
  Matrix6x3 g, qt_g;
  six_pipeline(model, data, base_pose, q, j, j_plus, g);
  triangular_inverses({&j, &j_plus}, {nullptr, &g}, {&u_j, &u}, {nullptr, &qt_g});
  Matrix12 x;
  gamma_inverse_from_qr(gamma_inputs(data), u, qt_g, x);
  SigmaMinima s;
  sigma_min_of_three(u_j, u, x, s.J, s.J_plus, s.gamma);
  return s;
}

// Two n = 6 configurations: the same arithmetic (bit for bit the two
// sigma_minima_six), the two Γ sharing SIMD lanes. (Four 6×6 problems in four lanes
// measured slower than two pairs: without AVX a four-lane vector is two SSE2 halves,
// and the kernels then run out of registers.)
void sigma_minima_six_pair(const Model& model, Data& data, const Pose& base_pose,
                           const JointVector& q0, const JointVector& q1, SigmaMinima& s0,
                           SigmaMinima& s1) {
  Matrix6 u_j[2], u[2];
  Matrix12 x[2];
  const JointVector* q[2] = {&q0, &q1};
  for (int c = 0; c < 2; ++c) {
    Matrix6 j, j_plus;
    Matrix6x3 g, qt_g;
    six_pipeline(model, data, base_pose, *q[c], j, j_plus, g);
    triangular_inverses({&j, &j_plus}, {nullptr, &g}, {&u_j[c], &u[c]}, {nullptr, &qt_g});
    gamma_inverse_from_qr(gamma_inputs(data), u[c], qt_g, x[c]);
  }
  std::array<double, 4> six;
  std::array<double, 2> gamma;
  sigma_min_of_three_pair({&u_j[0], &u[0], &u_j[1], &u[1]}, {&x[0], &x[1]}, six, gamma);
  s0 = SigmaMinima{six[0], six[1], gamma[0], 0.0};
  s1 = SigmaMinima{six[2], six[3], gamma[1], 0.0};
}

// Four n = 6 configurations: the same arithmetic again (bit for bit four
// sigma_minima_six), the eight 6×6 problems and the four Γ in four-lane vectors
// (sigma_min.h's four_lanes(); two pairs otherwise).
void sigma_minima_six_quad(const Model& model, Data& data, const Pose& base_pose,
                           const std::array<const JointVector*, 4>& q,
                           std::array<SigmaMinima, 4>& s,
                           const std::array<const HingeFactors*, 4>* factors) {
  Matrix6 j[4], j_plus[4], u_j[4], u[4];
  Matrix6x3 g[4], qt_g[4];
  Matrix12 x[4];
  GammaInputs inputs[4];
  for (int c = 0; c < 4; ++c) {
    six_pipeline(model, data, base_pose, *q[c], j[c], j_plus[c], g[c],
                 factors ? (*factors)[c] : nullptr);
    inputs[c] = gamma_inputs(data);
  }
  // Two lane groups, the four J and the four J⊕ (only J⊕ carries G_ωb).
  triangular_inverses_quad({&j[0], &j[1], &j[2], &j[3]}, {nullptr, nullptr, nullptr, nullptr},
                           {&u_j[0], &u_j[1], &u_j[2], &u_j[3]},
                           {nullptr, nullptr, nullptr, nullptr});
  triangular_inverses_quad({&j_plus[0], &j_plus[1], &j_plus[2], &j_plus[3]},
                           {&g[0], &g[1], &g[2], &g[3]}, {&u[0], &u[1], &u[2], &u[3]},
                           {&qt_g[0], &qt_g[1], &qt_g[2], &qt_g[3]});
  for (int c = 0; c < 4; ++c) gamma_inverse_from_qr(inputs[c], u[c], qt_g[c], x[c]);
  std::array<double, 8> six;
  std::array<double, 4> gamma;
  sigma_min_of_three_quad({&u_j[0], &u[0], &u_j[1], &u[1], &u_j[2], &u[2], &u_j[3], &u[3]},
                          {&x[0], &x[1], &x[2], &x[3]}, six, gamma);
  for (int c = 0; c < 4; ++c) s[c] = SigmaMinima{six[2 * c], six[2 * c + 1], gamma[c], 0.0};
}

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
  check_joint_count(model, q);
  if (model.joints() == 6) return sigma_minima_six(model, data, base_pose, q);
  run_pipeline(model, data, base_pose, q);
  gamma(model, data);
  SigmaMinima s;
  s.J = thin_sigma_min(data.J);
  s.J_plus = thin_sigma_min(data.J_plus);
  s.gamma = thin_sigma_min(data.gamma);
  return s;
}

void evaluate_sigma_min_pair(const Model& model, Data& data, const Pose& base_pose,
                             const JointVector& q0, const JointVector& q1, SigmaMinima& s0,
                             SigmaMinima& s1) {
  check_joint_count(model, q0);
  check_joint_count(model, q1);
  if (model.joints() == 6) return sigma_minima_six_pair(model, data, base_pose, q0, q1, s0, s1);
  s0 = evaluate_sigma_min(model, data, base_pose, q0);
  s1 = evaluate_sigma_min(model, data, base_pose, q1);
}

void evaluate_sigma_min_quad(const Model& model, Data& data, const Pose& base_pose,
                             const std::array<const JointVector*, 4>& q,
                             std::array<SigmaMinima, 4>& s,
                             const std::array<const HingeFactors*, 4>* factors) {
  for (const JointVector* c : q) check_joint_count(model, *c);
  if (model.joints() == 6) return sigma_minima_six_quad(model, data, base_pose, q, s, factors);
  for (int c = 0; c < 4; ++c) s[c] = evaluate_sigma_min(model, data, base_pose, *q[c]);
}

SigmaMinima evaluate_sigma_min_with_star(const Model& model, Data& data, const Pose& base_pose,
                                         const JointVector& q) {
  SigmaMinima s = evaluate_sigma_min(model, data, base_pose, q);
  mass_matrix(model, data);
  const ArmJacobian& j_star = generalized_jacobian(model, data);
  s.J_star = model.joints() == 6 ? sigma_min(Matrix6(j_star)) : thin_sigma_min(j_star);
  return s;
}

}  // namespace proofline::ffsm
