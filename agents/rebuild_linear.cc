// rebuild-linear: the CoM-cancellation study on src/ffsm under the linear mass law
// (constant cross-section), fixed-standoff leg by closed-form UR IK (agents/README.md).

#include "agents/common/agent_main.h"
#include "agents/common/com_study_ffsm.h"

int main(int argc, char** argv) {
  using namespace proofline::agents;
  return run_agent(
      argc, argv, {"rebuild-linear", kAgentVersion},
      "rebuild-linear: sigma_min of J, J+ and Gamma over the alpha grid on the fixed-bend and "
      "fixed-standoff legs, src/ffsm, linear mass law, closed-form IK (params: standoff "
      "{q_ref}, alpha, leg; mass_law must be \"linear\" if given).",
      [](const Job& job) {
        return ffsm_path::measure_com_cancellation(
            job, {proofline::ffsm::MassLaw::kLinear, proofline::ffsm::IkMethod::kClosedForm},
            "rebuild-linear");
      });
}
