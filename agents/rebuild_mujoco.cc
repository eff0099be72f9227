// rebuild-mujoco: the CoM-cancellation study on an independent computing path.
// Every Jacobian comes from MuJoCo's routines on an MJCF this agent writes itself
// from the DH table and the mass law; its fixed-standoff IK is its own damped least
// squares on MuJoCo's Jacobians. Nothing from src/ffsm (agents/README.md).

#include "agents/common/agent_main.h"
#include "agents/common/com_study_mujoco.h"

int main(int argc, char** argv) {
  using namespace proofline::agents;
  return run_agent(argc, argv, {"rebuild-mujoco", kAgentVersion},
                   "rebuild-mujoco: sigma_min of J, J+ and Gamma over the alpha grid on the "
                   "fixed-bend and fixed-standoff legs, every Jacobian from MuJoCo on a "
                   "self-written scaled MJCF (params: mass_law, standoff {q_ref}, alpha, leg).",
                   mujoco_path::measure_com_cancellation);
}
