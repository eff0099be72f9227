#pragma once
// Conditioning of the free flyer at one configuration: det J, singular values of
// J_nu_e, J⊕ and Γ, their minima and norms. Two entry points:
// - evaluate_conditioning: every number (full descending spectra by Jacobi SVD);
//   for reports and the `ffsm conditioning` command.
// - evaluate_sigma_min: only the three σ_min, fast (no SVD); for sweeps and maps.
//
// The fast method and its accuracy argument: sigma_min.h.

#include "src/ffsm/data.h"
#include "src/ffsm/model.h"
#include "src/ffsm/sigma_min.h"

namespace proofline::ffsm {

using SingularValues6 = Eigen::Matrix<double, 6, 1>;
using SingularValues12 = Eigen::Matrix<double, 12, 1>;

/// Everything `ffsm conditioning` prints. Singular values are descending.
struct Conditioning {
  double det_J = 0.0;                                       ///< det J_nu_e (m³)
  SingularValues6 sigma_J = SingularValues6::Zero();        ///< σ(J_nu_e)
  SingularValues6 sigma_J_plus = SingularValues6::Zero();   ///< σ(J⊕)
  SingularValues12 sigma_gamma = SingularValues12::Zero();  ///< σ(Γ)
  double sigma_min_J = 0.0;
  double sigma_min_J_plus = 0.0;
  double sigma_min_gamma = 0.0;
  /// σ(J*) of the free-floating system (dynamics.h: base unactuated, zero momentum).
  SingularValues6 sigma_J_star = SingularValues6::Zero();
  double sigma_min_J_star = 0.0;
  double norm_J = 0.0;       ///< spectral norm ‖J_nu_e‖₂ = σ_max
  double norm_Jv_bar = 0.0;  ///< spectral norm ‖Jv_bar‖₂
  double total_mass = 0.0;   ///< kg
};

/// The three minima, all a sweep needs.
struct SigmaMinima {
  double J = 0.0;       ///< σ_min(J_nu_e)
  double J_plus = 0.0;  ///< σ_min(J⊕)
  double gamma = 0.0;   ///< σ_min(Γ)
  double J_star = 0.0;  ///< σ_min(J*), only from evaluate_sigma_min_with_star
};

/// Runs the whole pipeline (FK, J, Jv_bar, J⊕, Γ, H and J*) and the SVDs.
Conditioning evaluate_conditioning(const Model& model, Data& data, const Pose& base_pose,
                                   const JointVector& q);

/// Runs the pipeline and the fast σ_min method of sigma_min.h (no Γ⁻¹ failure: a singular
/// J⊕ gives σ_min(J⊕) = σ_min(Γ) = 0). Allocation-free.
SigmaMinima evaluate_sigma_min(const Model& model, Data& data, const Pose& base_pose,
                               const JointVector& q);

/// evaluate_sigma_min plus σ_min(J*) (mass matrix, generalized Jacobian, fast σ_min of
/// sigma_min.h on J*). For `ffsm map --quantity J_star`.
SigmaMinima evaluate_sigma_min_with_star(const Model& model, Data& data, const Pose& base_pose,
                                         const JointVector& q);

/// Descending singular values (Eigen::JacobiSVD, values only).
SingularValues6 singular_values(const Matrix6& a);
SingularValues12 singular_values(const Matrix12& a);

}  // namespace proofline::ffsm
