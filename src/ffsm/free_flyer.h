#pragma once
// The free-flying (base actuated) quantities of docs/design.md §3: the circumcentroidal
// Jacobian J⊕ (Giordano et al. 2019) and the map Γ from (v_b, ω_b, q̇) to
// (v_c, ω_b, ν_e⊕), with its closed-form inverse.
//
// Notation: R_eb = R_teᵀ R_tb, p_bc = R_tbᵀ(p_tc − p_tb), p_ec = R_teᵀ(p_tc − p_te),
// G_ωb = [[p_ec]× R_eb ; R_eb] (6×3).

#include "src/ffsm/data.h"
#include "src/ffsm/model.h"

namespace proofline::ffsm {

/// J⊕ = J_nu_e − [R_eb; 0₃]·Jv_bar (6×n, camera frame); the CoM correction touches
/// only the three translation rows. Also stores J_nu_e (LOCAL) in data.J.
/// \pre forward_kinematics, center_of_mass and com_jacobian ran.
const ArmJacobian& circumcentroidal_jacobian(const Model& model, Data& data);

/// Γ (12×(6+n)):
///   [ R_tb   −R_tb [p_bc]×   R_tb Jv_bar ]
///   [ 0      I₃              0           ]
///   [ 0₆ₓ₃   G_ωb            J⊕          ]
/// \pre circumcentroidal_jacobian ran. Fills data.gamma.
const Gamma& gamma(const Model& model, Data& data);

/// Γ⁻¹ in closed form (docs/design.md §3), from J⊕⁻¹:
///   [ R_tbᵀ  [p_bc]× + Jv_bar J⊕⁻¹ G_ωb   −Jv_bar J⊕⁻¹ ]
///   [ 0      I₃                           0            ]
///   [ 0      −J⊕⁻¹ G_ωb                   J⊕⁻¹         ]
/// \pre circumcentroidal_jacobian ran (Γ itself is not needed).
/// Γ is square only for n = 6; for any other n this returns false.
/// \return false, leaving data.gamma_inv unspecified, when n ≠ 6 or J⊕ is singular to working
/// precision (a zero LU pivot or a non-finite inverse); true and data.gamma_inv otherwise.
bool gamma_inverse(const Model& model, Data& data);

/// The closed form of gamma_inverse from a J⊕⁻¹ the caller already has, into `out`.
/// \pre n = 6, circumcentroidal_jacobian ran; `j_plus_inverse` is J⊕⁻¹.
void gamma_inverse_from(const Data& data, const Matrix6& j_plus_inverse, Matrix12& out);

/// G_ωb = [[p_ec]× R_eb ; R_eb] (6×3). \pre center_of_mass ran.
Eigen::Matrix<double, 6, 3> omega_coupling(const Data& data);

}  // namespace proofline::ffsm
