#pragma once
// Inertia of the free flyer and the free-floating generalized Jacobian.
//
// Generalized velocity ν = (v_b, ω_b, q̇), dim 6+n: the base twist in the base
// frame (Pinocchio free-flyer LOCAL) then the joint rates.
//
// MuJoCo's free joint orders qvel as (linear velocity of the body origin in WORLD
// axes, angular velocity in BODY axes, then the hinges), so
//     qvel_mujoco = T ν,  T = blockdiag(R_tb, I₃, I_n),
// and, kinetic energy being the same, M_ours = Tᵀ M_mujoco T (mj_fullM gives
// M_mujoco). Only the linear base rows/columns differ, by R_tb.

#include "src/ffsm/data.h"
#include "src/ffsm/model.h"

namespace proofline::ffsm {

/// The (6+n)² joint-space inertia matrix H by the composite-rigid-body algorithm,
/// in the ν ordering above. Its block M[0:3, 6:] is m·Jv_bar.
/// \pre forward_kinematics ran. Fills data.M.
const MassMatrix& mass_matrix(const Model& model, Data& data);

/// The Umetani–Yoshida generalized Jacobian of the free-floating (unactuated base,
/// zero momentum) system, J* = J_m − J_b H_b⁻¹ H_bm, camera frame (LOCAL), 6×n.
/// J_m = J_nu_e, J_b = frame_base_jacobian(LOCAL), H_b = M[0:6,0:6], H_bm = M[0:6,6:].
/// Its singularities depend on the masses (dynamic singularities).
/// \pre mass_matrix ran. Fills data.J_star.
const ArmJacobian& generalized_jacobian(const Model& model, Data& data);

}  // namespace proofline::ffsm
