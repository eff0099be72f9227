#pragma once
// The smallest singular value of a small square matrix, fast and without an SVD.
//
// Method. σ_min(A) = 1/‖A⁻¹‖₂ = 1/√λ_max(A⁻ᵀA⁻¹): A⁻¹ from an LU factorization with
// partial pivoting, or any X with ‖X‖₂ = ‖A⁻¹‖₂ (R⁻¹ of a QR, triangular_inverses; for
// Γ, the closed-form inverse of free_flyer.h built on J⊕'s, conditioning.cc), then the
// largest eigenvalue of the symmetric Gram matrix by Householder
// tridiagonalization and Laguerre's method on the tridiagonal's characteristic
// polynomial. For Γ a power iteration with a Chebyshev acceleration comes first: where
// its Kato–Temple certificate holds (most postures: λ_max of Γ's Gram usually stands
// well apart) its Rayleigh quotient is the answer, and only the other postures are
// tridiagonalized. Why not the eigenvalues of AᵀA: squaring loses every σ below
// √ε·σ_max ≈ 1e-8, so a singular Γ would read 1e-8 instead of ~1e-17. The largest
// eigenvalue of A⁻ᵀA⁻¹ is computed to relative accuracy O(ε), and A⁻¹ by a backward
// stable LU, so the absolute error of σ_min is O(ε·‖A‖), like an SVD's.
//
// Why hand-written kernels and not Eigen's PartialPivLU, Tridiagonalization and
// matrix product: for 6×6 and 12×12 those dispatch to blocked, dynamic-size code
// whose set-up costs more than the arithmetic; these loops have compile-time sizes.
// The several-at-once entry points put independent problems into the lanes of one
// vector, two (SSE2) or four (AVX2, where four_lanes()), bit for bit the one-at-a-time
// results (sigma_min.cc says why).
// Tested against Eigen::JacobiSVD, HouseholderQR and SelfAdjointEigenSolver
// (tests/ffsm/sigma_min_test.cc); timed in bench/ffsm/conditioning_bench.cc.

#include <array>

#include "src/ffsm/data.h"
#include "src/ffsm/spatial.h"

namespace proofline::ffsm {

/// σ_min(A) by the method above; 0 when LU meets an exactly zero pivot or A⁻¹ is not
/// finite. Allocation-free.
double sigma_min(const Matrix6& a);

/// σ_min(A) = 1/‖A⁻¹‖₂ from a precomputed A⁻¹; 0 when A⁻¹ has a non-finite entry.
double sigma_min_from_inverse(const Matrix6& a_inverse);
double sigma_min_from_inverse(const Matrix12& a_inverse);

/// sigma_min_from_inverse of two matrices at once, one a SIMD lane: each result is bit
/// for bit sigma_min_from_inverse's, in less time than one after the other.
void sigma_min_from_inverses(const Matrix6& a_inverse, const Matrix6& b_inverse, double& a_sigma,
                             double& b_sigma);

/// σ_min(Γ) = 1/‖X‖₂ for X = Γ⁻¹·blockdiag(R_tb, I₃, I₆), which has the shape
/// [[I₃, A, B], [0, I₃, 0], [0, C, K]] (block sizes 3, 3, 6; conditioning.cc builds it
/// from free_flyer.h's closed form): sigma_min_from_inverse(X) with the Gram matrix
/// XXᵀ assembled from A, B, C and K. \pre the identity and zero blocks are exact.
double sigma_min_from_gamma_inverse(const Matrix12& x);

/// sigma_min_from_gamma_inverse of two matrices at once, one a SIMD lane (bit for bit the
/// same results).
void sigma_min_from_gamma_inverses(const Matrix12& x, const Matrix12& y, double& x_sigma,
                                   double& y_sigma);

/// sigma_min_from_inverses(a, b) and sigma_min_from_gamma_inverse(x) in one call, bit
/// for bit their results: the three Laguerre solves advance in one loop, so that their
/// dependency chains overlap (one n = 6 evaluation's σ_min step).
void sigma_min_of_three(const Matrix6& a_inverse, const Matrix6& b_inverse, const Matrix12& gamma_x,
                        double& a_sigma, double& b_sigma, double& gamma_sigma);

/// sigma_min_of_three for two evaluations, (a₀, b₀, x₀) and (a₁, b₁, x₁): six_inverses
/// = {a₀, b₀, a₁, b₁}, six_sigmas likewise; the two Γ share SIMD lanes. Bit for bit two
/// sigma_min_of_three calls.
void sigma_min_of_three_pair(const std::array<const Matrix6*, 4>& six_inverses,
                             const std::array<const Matrix12*, 2>& gamma_x,
                             std::array<double, 4>& six_sigmas,
                             std::array<double, 2>& gamma_sigmas);

/// sigma_min_of_three for four evaluations: six_inverses = {a₀, b₀, …, a₃, b₃}, the
/// four Γ in the lanes of one AVX2 vector where four_lanes() holds (else two
/// sigma_min_of_three_pair calls). Bit for bit four sigma_min_of_three calls.
void sigma_min_of_three_quad(const std::array<const Matrix6*, 8>& six_inverses,
                             const std::array<const Matrix12*, 4>& gamma_x,
                             std::array<double, 8>& six_sigmas,
                             std::array<double, 4>& gamma_sigmas);

/// Whether the kernels run compiled for AVX2 (four lanes a vector): the CPU has AVX2
/// and set_four_lanes(false) was not called. Either way every result is the same, bit
/// for bit (lane-wise IEEE arithmetic without FMA, in the same order); only the time
/// differs.
bool four_lanes();
/// Turns the AVX2 kernels off (false) or back on where the CPU has them (true): for the
/// tests and benchmarks that compare the two builds. Safe to call from any thread.
void set_four_lanes(bool enabled);

using Matrix6x3 = Eigen::Matrix<double, 6, 3>;

/// For each of two problems, one a SIMD lane: the Householder QR A = QR of the
/// 6×6 A, then r_inverse = R⁻¹ (upper triangular, by back substitution) and, where g
/// and qt_g are given (not null), qt_g = QᵀG. σ(R⁻¹) = σ(A⁻¹), so
/// sigma_min_from_inverse(R⁻¹) is σ_min(A) with an SVD's O(ε·‖A‖) accuracy: QR is
/// backward stable and the triangular solve's error is relative to ‖R⁻¹‖. Cheaper
/// than invert() (no pivoting, half the arithmetic, no product for the Gram's
/// orthogonal factor). r_inverse is not finite where R has a zero diagonal entry.
void triangular_inverses(const std::array<const Matrix6*, 2>& a,
                         const std::array<const Matrix6x3*, 2>& g,
                         const std::array<Matrix6*, 2>& r_inverse,
                         const std::array<Matrix6x3*, 2>& qt_g);

/// triangular_inverses for four problems (bit for bit two triangular_inverses calls).
void triangular_inverses_quad(const std::array<const Matrix6*, 4>& a,
                              const std::array<const Matrix6x3*, 4>& g,
                              const std::array<Matrix6*, 4>& r_inverse,
                              const std::array<Matrix6x3*, 4>& qt_g);

/// A⁻¹ by LU with partial pivoting. \return false, leaving `inverse` unspecified, for
/// an exactly zero pivot or a non-finite result.
bool invert(const Matrix6& a, Matrix6& inverse);

/// λ_max of a symmetric positive semi-definite matrix (only the lower triangle is
/// read); 0 for the zero matrix.
double largest_eigenvalue(const Matrix6& symmetric);
double largest_eigenvalue(const Matrix12& symmetric);

/// λ_max of a symmetric positive semi-definite 12×12 matrix (only the lower triangle is
/// read) by the certified power iteration that σ_min(Γ) tries first (sigma_min.cc: a
/// Kato–Temple bound with λ₂ ≤ √(‖S‖_F² − ρ²)). `certified` is false, and the result 0,
/// where the iteration cannot vouch for its result within a relative 2⁻⁵⁰ (plus
/// rounding); the kernels then take the tridiagonal path. Exposed for the tests.
double certified_largest_eigenvalue(const Matrix12& symmetric, bool& certified);

}  // namespace proofline::ffsm
