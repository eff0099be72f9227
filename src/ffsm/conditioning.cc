#include "ffsm/conditioning.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "ffsm/free_flyer.h"
#include "ffsm/kinematics.h"

namespace proofline::ffsm {
namespace {

// Largest eigenvalue of a symmetric positive semi-definite matrix: Householder
// tridiagonalization T, then the largest root of det(T − xI) by Laguerre's method
// from Gershgorin's upper bound. For x above every eigenvalue, Laguerre's iterates
// decrease monotonically to the largest one and converge cubically (3-5 steps); the LDLᵀ pivots
// d_k of T − xI (all negative there) give p'/p and (p'/p)' without overflow.
template <int N>
double largest_eigenvalue(const Eigen::Matrix<double, N, N>& symmetric) {
  const Eigen::Tridiagonalization<Eigen::Matrix<double, N, N>> tridiagonal(symmetric);
  const Eigen::Matrix<double, N, 1> a = tridiagonal.diagonal();
  const Eigen::Matrix<double, N - 1, 1> b = tridiagonal.subDiagonal();
  double x = 0.0;
  for (int k = 0; k < N; ++k) {
    const double radius = (k > 0 ? std::abs(b(k - 1)) : 0.0) + (k < N - 1 ? std::abs(b(k)) : 0.0);
    x = std::max(x, a(k) + radius);
  }
  if (!(x > 0.0)) return 0.0;
  constexpr double kTiny = 1e-300;
  for (int iteration = 0; iteration < 50; ++iteration) {
    double d = a(0) - x, d1 = -1.0, d2 = 0.0;  // pivot and its first two x-derivatives
    if (d == 0.0) d = -kTiny;
    double inv = 1.0 / d;                       // one division per pivot
    double g = d1 * inv, h = d2 * inv - g * g;  // Σ d'/d and Σ (d''/d − (d'/d)²)
    for (int k = 1; k < N; ++k) {
      const double beta = b(k - 1) * b(k - 1);
      const double next = (a(k) - x) - beta * inv;
      const double next1 = -1.0 + beta * d1 * inv * inv;
      const double next2 = beta * (d2 - 2.0 * d1 * d1 * inv) * inv * inv;
      d = next == 0.0 ? -kTiny : next;
      d1 = next1;
      d2 = next2;
      inv = 1.0 / d;
      const double ratio = d1 * inv;
      g += ratio;
      h += d2 * inv - ratio * ratio;
    }
    // g = p'/p = Σ 1/(x − λ_i) and H = g² − p''/p = −h. Above the spectrum g > 0; once
    // rounding puts x a hair below λ_max, g < 0 and the step changes sign: taking the
    // denominator's sign from g keeps Laguerre on the nearest (largest) root.
    const double root = std::sqrt(std::max(0.0, (N - 1) * (N * -h - g * g)));
    const double step = N / (g + std::copysign(root, g));
    if (!std::isfinite(step)) break;
    x -= step;
    if (std::abs(step) <= 1e-14 * x) break;
  }
  return x;
}

template <int N>
double sigma_min_of_inverse(const Eigen::Matrix<double, N, N>& inverse) {
  if (!inverse.allFinite()) return 0.0;
  const double norm_squared = largest_eigenvalue<N>(inverse.transpose() * inverse);
  return norm_squared > 0.0 ? 1.0 / std::sqrt(norm_squared) : 0.0;
}

// J⊕⁻¹ from an LU factorization, or false for an exactly zero pivot.
bool invert(const Matrix6& a, Matrix6& inverse) {
  const Eigen::PartialPivLU<Matrix6> lu(a);
  const auto pivots = lu.matrixLU().diagonal();
  for (int i = 0; i < 6; ++i) {
    if (pivots(i) == 0.0) return false;
  }
  inverse = lu.inverse();
  return inverse.allFinite();
}

void run_pipeline(const Model& model, Data& data, const Pose& base_pose, const JointVector& q) {
  forward_kinematics(model, data, base_pose, q);
  center_of_mass(model, data);
  com_jacobian(model, data);
  circumcentroidal_jacobian(model, data);
}

}  // namespace

SingularValues6 singular_values(const Matrix6& a) {
  return Eigen::JacobiSVD<Matrix6>(a).singularValues();
}

SingularValues12 singular_values(const Matrix12& a) {
  return Eigen::JacobiSVD<Matrix12>(a).singularValues();
}

double sigma_min_from_inverse(const Matrix6& a_inverse) {
  return sigma_min_of_inverse<6>(a_inverse);
}

double sigma_min_from_inverse(const Matrix12& a_inverse) {
  return sigma_min_of_inverse<12>(a_inverse);
}

double sigma_min(const Matrix6& a) {
  Matrix6 inverse;
  return invert(a, inverse) ? sigma_min_of_inverse<6>(inverse) : 0.0;
}

Conditioning evaluate_conditioning(const Model& model, Data& data, const Pose& base_pose,
                                   const JointVector& q) {
  run_pipeline(model, data, base_pose, q);
  gamma(model, data);
  Conditioning c;
  c.det_J = data.J.determinant();
  c.sigma_J = singular_values(Matrix6(data.J));
  c.sigma_J_plus = singular_values(Matrix6(data.J_plus));
  c.sigma_gamma = singular_values(Matrix12(data.gamma));
  c.sigma_min_J = c.sigma_J(5);
  c.sigma_min_J_plus = c.sigma_J_plus(5);
  c.sigma_min_gamma = c.sigma_gamma(11);
  c.norm_J = c.sigma_J(0);
  c.norm_Jv_bar = Eigen::JacobiSVD<ComJacobian>(data.Jv_bar).singularValues()(0);
  c.total_mass = data.total_mass;
  return c;
}

SigmaMinima evaluate_sigma_min(const Model& model, Data& data, const Pose& base_pose,
                               const JointVector& q) {
  run_pipeline(model, data, base_pose, q);
  SigmaMinima s;
  s.J = sigma_min(Matrix6(data.J));
  Matrix6 k;                              // J⊕⁻¹
  if (!invert(data.J_plus, k)) return s;  // J⊕ exactly singular: Γ is too
  s.J_plus = sigma_min_of_inverse<6>(k);
  // Γ⁻¹ in closed form (free_flyer.h), times blockdiag(R_tb, I₃, I₆) on the right: an
  // orthogonal factor, so the singular values are Γ⁻¹'s, and the R_tbᵀ block becomes I₃.
  const Vector3 p_bc =
      data.base_pose.rotation.transpose() * (data.com - data.base_pose.translation);
  const Eigen::Matrix<double, 6, 3> k_g = k * omega_coupling(data);
  Matrix12 inv;
  inv.setZero();
  inv.block<3, 3>(0, 0).setIdentity();
  inv.block<3, 3>(0, 3) = skew(p_bc) + data.Jv_bar * k_g;
  inv.block<3, 6>(0, 6) = -data.Jv_bar * k;
  inv.block<3, 3>(3, 3).setIdentity();
  inv.block<6, 3>(6, 3) = -k_g;
  inv.block<6, 6>(6, 6) = k;
  s.gamma = sigma_min_of_inverse<12>(inv);
  return s;
}

}  // namespace proofline::ffsm
