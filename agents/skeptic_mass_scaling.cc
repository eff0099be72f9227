// skeptic-mass-scaling: does the CoM-cancellation verdict depend on the mass law or
// the base mass? One variant per (mass law, base mass): the fixed-bend leg at the
// given standoff's joint angles, on src/ffsm (agents/README.md).

#include <cstdio>

#include "agents/common/agent_main.h"
#include "agents/common/computing_path.h"
#include "agents/common/configurations.h"
#include "agents/common/ffsm_path.h"
#include "agents/common/leg_measurement.h"

namespace proofline::agents {
namespace {

Measurement measure(const Job& job) {
  const std::vector<ffsm::MassLaw> laws = ffsm_path::mass_laws_param(job, "mass_laws");
  const std::vector<double> base_masses = job.positive_list_param("base_masses");
  const JointAngles q_ref = job.standoff_param("standoff");
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const ffsm::Model model = ffsm_path::load_job_model(job);
  const int elbow = ffsm_path::leg_elbow_joint(job, model);

  Measurement out;
  for (ffsm::MassLaw law : laws) {
    for (double base_mass : base_masses) {
      const ffsm::ScalingFamily family = ffsm_path::family_with_base_mass(job, law, base_mass);
      const LegMeasurement leg = ffsm_path::fixed_bend(model, family, alphas, q_ref, elbow);
      nlohmann::json metrics = nlohmann::json::object();
      add_leg_metrics(metrics, leg, "");
      metrics.erase("sin_theta3");  // held by construction on this leg
      char label[96];
      std::snprintf(label, sizeof label, "%s, base %g kg", ffsm::mass_law_name(law).c_str(),
                    base_mass);
      out.variants.push_back(
          {{"label", label},
           {"params", {{"mass_law", ffsm::mass_law_name(law)}, {"base_mass", base_mass}}},
           {"metrics", metrics}});
    }
  }
  out.checks.push_back(ffsm_path::fidelity_check(
      model, laws, check_configurations(q_ref, job.seed()), job.model_path()));
  out.notes = {{"computing_path",
                "src/ffsm (scale with a base-mass override, fixed_bend_leg; sigma_min by "
                "evaluate_conditioning, Jacobi SVD)"},
               {"leg", "fixed-bend (joint angles of the standoff held)"},
               {"variants", laws.size() * base_masses.size()}};
  out.computing_path = computing_path_of(
      job, "src/ffsm", "params.alpha grid, fixed-bend leg, one variant per mass law x base mass",
      "none: one value per alpha and variant",
      ffsm_path::computing_sources(ffsm::IkMethod::kClosedForm,
                                   {"agents/skeptic_mass_scaling.cc"}));
  return out;
}

}  // namespace
}  // namespace proofline::agents

int main(int argc, char** argv) {
  using namespace proofline::agents;
  return run_agent(argc, argv, {"skeptic-mass-scaling", kAgentVersion},
                   "skeptic-mass-scaling: sigma_min(J), sigma_min(J+), sigma_min(Gamma) and "
                   "Gamma/arm over the alpha grid on the fixed-bend leg, one variant per mass "
                   "law x base mass (params: mass_laws, base_masses, standoff {q_ref}, alpha).",
                   measure);
}
