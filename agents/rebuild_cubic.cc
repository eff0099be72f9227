// rebuild-cubic: the CoM-cancellation study on src/ffsm under the cubic mass law
// (geometric similarity), fixed-standoff leg by src/ffsm's damped least squares IK, and
// σ_min from Jacobians by central differences of src/ffsm's forward kinematics and
// centre of mass, not from its analytic Jacobians (ffsm_differences.h; agents/README.md).

#include "agents/common/agent_main.h"
#include "agents/common/com_study_ffsm.h"

int main(int argc, char** argv) {
  using namespace proofline::agents;
  return run_agent(
      argc, argv, {"rebuild-cubic", kAgentVersion},
      "rebuild-cubic: sigma_min of J, J+ and Gamma over the alpha grid on the fixed-bend and "
      "fixed-standoff legs, src/ffsm, cubic mass law, numerical IK, Jacobians by central "
      "differences of the forward kinematics (params: standoff {q_ref}, alpha, leg; mass_law "
      "must be \"cubic\" if given).",
      [](const Job& job) {
        return ffsm_path::measure_com_cancellation(
            job,
            {proofline::ffsm::MassLaw::kCubic, proofline::ffsm::IkMethod::kNumerical,
             /*difference_jacobians=*/true},
            "rebuild-cubic");
      });
}
