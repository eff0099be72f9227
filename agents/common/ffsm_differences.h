#pragma once
// rebuild-cubic's own route to σ_min of J, J⊕ and Γ on a src/ffsm model: every Jacobian
// by central differences of src/ffsm's forward kinematics and centre of mass (never its
// analytic frame_jacobian, com_jacobian, circumcentroidal_jacobian or gamma), J⊕ and Γ
// assembled here by the docs/design.md §3 formulas, singular values by Eigen's BDCSVD
// (not the Jacobi SVD of ffsm::evaluate_conditioning). It shares with rebuild-linear the
// model, the scaling and the legs' joint angles, and nothing that turns q into σ.
//
// The base is at the identity (the standoff convention), so T's axes are the base's:
//   J      = [R_teᵀ ∂p_te/∂q; vee(R_teᵀ ∂R_te/∂q)]                     (LOCAL, 6×n)
//   Jv_bar = ∂p_tc/∂q                                                   (3×n)
//   J⊕     = J − [R_teᵀ; 0]·Jv_bar
//   Γ      = [[I, −[p_c]×, Jv_bar]; [0, I, 0]; [0, [[p_ec]×R_teᵀ; R_teᵀ], J⊕]],
//            p_ec = R_teᵀ(p_tc − p_te).

#include "agents/common/leg_measurement.h"
#include "src/ffsm/model.h"
#include "src/ffsm/studies.h"

namespace proofline::agents::ffsm_path {

struct DifferenceSigmas {
  double sigma_J = 0.0;
  double sigma_plus = 0.0;
  double sigma_gamma = 0.0;
};

/// σ_min of J, J⊕ and Γ at q on `model` by the differences above (step 1e-6 rad).
DifferenceSigmas difference_sigmas(const ffsm::Model& model, const ffsm::JointVector& q);

/// `leg` with every ok point's σ_min re-evaluated by difference_sigmas on
/// scale(model, α, law) at the point's joint angles.
LegMeasurement with_difference_sigmas(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                                      const LegMeasurement& leg);

}  // namespace proofline::agents::ffsm_path
