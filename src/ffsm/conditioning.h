#pragma once
// Conditioning of the free flyer at one configuration, for a chain of n hinges:
// singular values of J_nu_e (6×n), J⊕ (6×n), Γ (12×(6+n)) and J* (6×n), their minima
// and norms, det J (n = 6 only) and Yoshikawa's manipulability. Two entry points:
// - evaluate_conditioning: every number (full descending spectra by a thin Jacobi
//   SVD); for reports and the `ffsm conditioning` command.
// - evaluate_sigma_min: only the σ_min, fast; for sweeps and maps.
//
// A 6×n matrix has min(6, n) singular values and σ_min is the smallest of them; Γ has
// min(12, 6 + n). For n = 6 the pipeline runs on compile-time 6×6 matrices
// (chain_kernels.h) and the fast method of sigma_min.h takes σ_min (square J, J⊕ and
// Γ: J and J⊕ by Householder QR, σ_min from R⁻¹, Γ⁻¹ in closed form from J⊕'s QR). For any other n
// the matrices are not square: a Householder QR reduces each to its triangular factor R (σ(R) =
// σ(A), backward stable), and σ_min(R) comes from sigma_min.h when R is 6×6 or 12×12 (a redundant
// arm) or from Jacobi for the small R of n < 6. Both keep small σ accurate to O(ε·‖A‖); the
// squared-Gram shortcut would not.

#include <array>
#include <optional>

#include "src/ffsm/data.h"
#include "src/ffsm/kinematics.h"
#include "src/ffsm/model.h"
#include "src/ffsm/sigma_min.h"

namespace proofline::ffsm {

using SingularValues6 = Eigen::Matrix<double, 6, 1>;
using SingularValues12 = Eigen::Matrix<double, 12, 1>;
/// Up to 12 descending singular values (min(rows, cols) of the matrix they belong to).
using SingularValues = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 12, 1>;

/// Everything `ffsm conditioning` prints. Singular values are descending.
struct Conditioning {
  int joints = 0;               ///< n
  std::optional<double> det_J;  ///< det J_nu_e (m³); only for n = 6 (square J)
  /// Yoshikawa's manipulability √det(J Jᵀ) for n ≥ 6 (√det(Jᵀ J) for n < 6): the
  /// product of σ(J). Equals |det J| for n = 6.
  double manipulability = 0.0;
  SingularValues sigma_J;       ///< σ(J_nu_e), min(6, n) values
  SingularValues sigma_J_plus;  ///< σ(J⊕), min(6, n)
  SingularValues sigma_gamma;   ///< σ(Γ), min(12, 6 + n)
  double sigma_min_J = 0.0;
  double sigma_min_J_plus = 0.0;
  double sigma_min_gamma = 0.0;
  /// σ(J*) of the free-floating system (dynamics.h: base unactuated, zero momentum).
  SingularValues sigma_J_star;
  double sigma_min_J_star = 0.0;
  double norm_J = 0.0;       ///< spectral norm ‖J_nu_e‖₂ = σ_max
  double norm_Jv_bar = 0.0;  ///< spectral norm ‖Jv_bar‖₂
  double total_mass = 0.0;   ///< kg
};

/// The minima, all a sweep needs.
struct SigmaMinima {
  double J = 0.0;       ///< σ_min(J_nu_e)
  double J_plus = 0.0;  ///< σ_min(J⊕)
  double gamma = 0.0;   ///< σ_min(Γ)
  double J_star = 0.0;  ///< σ_min(J*), only from evaluate_sigma_min_with_star
};

/// Runs the whole pipeline (FK, J, Jv_bar, J⊕, Γ, H and J*) and the SVDs.
/// \throws std::invalid_argument when q does not have model.joints() entries.
Conditioning evaluate_conditioning(const Model& model, Data& data, const Pose& base_pose,
                                   const JointVector& q);

/// Runs the pipeline and the fast σ_min (n = 6: sigma_min.h, where a singular J⊕ gives
/// σ_min(J⊕) = σ_min(Γ) = 0; other n: QR, then sigma_min.h or Jacobi on R).
/// Allocation-free. \throws std::invalid_argument when q does not have n entries.
SigmaMinima evaluate_sigma_min(const Model& model, Data& data, const Pose& base_pose,
                               const JointVector& q);

/// evaluate_sigma_min at two configurations, bit for bit the two single calls (the
/// map's neighbouring cells): for n = 6 their kernels share SIMD lanes, which takes
/// less time than two calls; other n evaluate one after the other. `data` holds the
/// second configuration's pipeline afterwards. Allocation-free.
/// \throws std::invalid_argument when q0 or q1 does not have n entries.
void evaluate_sigma_min_pair(const Model& model, Data& data, const Pose& base_pose,
                             const JointVector& q0, const JointVector& q1, SigmaMinima& s0,
                             SigmaMinima& s1);

/// evaluate_sigma_min at four configurations, bit for bit the four single calls: for
/// n = 6 their kernels share four-lane vectors where the CPU has AVX2 (sigma_min.h's
/// four_lanes()), two pairs otherwise; other n evaluate one after the other. `data`
/// holds the last configuration's pipeline afterwards. Allocation-free. `factors`:
/// null, or for each configuration its HingeFactors (kinematics.h), which then are not
/// recomputed (same results).
/// \pre (*factors)[c] holds set_hinge_factor(model, i, (*q[c])[i]) for every joint i.
/// \throws std::invalid_argument when a configuration does not have n entries.
void evaluate_sigma_min_quad(const Model& model, Data& data, const Pose& base_pose,
                             const std::array<const JointVector*, 4>& q,
                             std::array<SigmaMinima, 4>& s,
                             const std::array<const HingeFactors*, 4>* factors = nullptr);

/// evaluate_sigma_min plus σ_min(J*) (mass matrix, generalized Jacobian). For
/// `ffsm map --quantity J_star`.
SigmaMinima evaluate_sigma_min_with_star(const Model& model, Data& data, const Pose& base_pose,
                                         const JointVector& q);

/// Descending singular values (Eigen::JacobiSVD, values only).
SingularValues6 singular_values(const Matrix6& a);
SingularValues12 singular_values(const Matrix12& a);
/// Of a 6×n arm Jacobian: min(6, n) values.
SingularValues singular_values(const ArmJacobian& a);
/// Of Γ: min(12, 6 + n) values.
SingularValues singular_values(const Gamma& a);

}  // namespace proofline::ffsm
