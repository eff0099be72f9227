#pragma once
// The CoM-cancellation measurement of rebuild-linear and rebuild-cubic, on src/ffsm
// (params: mass_law, standoff {"q_ref": [6]}, alpha, leg). The standoff is the
// camera pose, in the base frame, of the job's model at α = 1 with q_ref.

#include <string>

#include "agents/common/job.h"
#include "agents/common/result.h"
#include "src/ffsm/scaling.h"
#include "src/ffsm/studies.h"

namespace proofline::agents::ffsm_path {

/// What distinguishes one ffsm rebuild from another: its own mass law (params must
/// name the same law or none), its IK on the fixed-standoff leg, and how σ_min is
/// computed from the legs' joint angles: src/ffsm's analytic Jacobians and Jacobi SVD
/// (evaluate_conditioning), or central differences of its forward kinematics and
/// centre of mass with BDCSVD (ffsm_differences.h).
struct RebuildAssumptions {
  ffsm::MassLaw mass_law = ffsm::MassLaw::kLinear;
  ffsm::IkMethod ik = ffsm::IkMethod::kClosedForm;
  bool difference_jacobians = false;
};

/// InputError when params.mass_law names a different law than the agent's own.
Measurement measure_com_cancellation(const Job& job, const RebuildAssumptions& assumptions,
                                     const std::string& agent_name);

}  // namespace proofline::agents::ffsm_path
