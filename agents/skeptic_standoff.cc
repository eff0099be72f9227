// skeptic-standoff: does the CoM-cancellation verdict depend on the standoff chosen?
// One variant per (standoff, leg), on src/ffsm (agents/README.md).

#include <cstdio>
#include <string>

#include "agents/common/agent_main.h"
#include "agents/common/computing_path.h"
#include "agents/common/configurations.h"
#include "agents/common/ffsm_path.h"
#include "agents/common/leg_measurement.h"

namespace proofline::agents {
namespace {

Measurement measure(const Job& job) {
  const ffsm::MassLaw law = ffsm_path::mass_law_param(job, "mass_law");
  std::vector<Leg> legs;
  const std::vector<std::string> leg_names = job.string_list_param("legs");
  for (std::size_t i = 0; i < leg_names.size(); ++i) {
    legs.push_back(parse_leg(leg_names[i], job.origin(), job.param_path("legs").index(i)));
  }
  const std::vector<JointAngles> standoffs = job.standoff_list_param("standoffs");
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const ffsm::Model model = ffsm_path::load_job_model(job);
  const int elbow = ffsm_path::leg_elbow_joint(job, model);
  ffsm::ScalingFamily family;
  family.mass_law = law;
  family.options = ffsm_path::scale_options(job);

  Measurement out;
  nlohmann::json leg_details = nlohmann::json::array();
  bool all_ok = true;
  for (std::size_t s = 0; s < standoffs.size(); ++s) {
    for (Leg leg_kind : legs) {
      const LegMeasurement leg =
          leg_kind == Leg::kFixedBend
              ? ffsm_path::fixed_bend(model, family, alphas, standoffs[s], elbow)
              : ffsm_path::fixed_standoff(model, family, alphas, standoffs[s],
                                          ffsm::IkMethod::kAuto, elbow);
      all_ok = all_ok && leg.all_ok();
      nlohmann::json metrics = nlohmann::json::object();
      add_leg_metrics(metrics, leg, "");
      const JointAngles& q = standoffs[s];
      const std::string label = "standoff " + std::to_string(s + 1) + " (q_ref " +
                                angles_text(q, " ") + "), " + leg_name(leg_kind);
      out.variants.push_back({{"label", label},
                              {"params",
                               {{"standoff", {{"q_ref", standoffs[s]}}},
                                {"leg", leg_name(leg_kind)},
                                {"mass_law", ffsm::mass_law_name(law)}}},
                              {"metrics", metrics}});
      nlohmann::json detail = leg_notes(leg);
      detail["label"] = label;
      leg_details.push_back(detail);
    }
  }
  out.checks.push_back(ffsm_path::fidelity_check(
      model, {law}, check_configurations(standoffs[0], job.seed()), job.model_path()));
  out.notes = {{"computing_path",
                "src/ffsm (fixed_bend_leg, fixed_standoff_leg; sigma_min by "
                "evaluate_conditioning, Jacobi SVD)"},
               {"ik", ffsm_path::ik_method_name(ffsm::IkMethod::kAuto)},
               {"mass_law", ffsm::mass_law_name(law)},
               {"legs", leg_details}};
  if (!all_ok) out.notes["warning"] = "IK failed at some alpha: those points are null";
  out.computing_path = computing_path_of(
      job, "src/ffsm", "params.alpha grid, one variant per standoff x leg",
      "none: one value per alpha and variant",
      ffsm_path::computing_sources(ffsm::IkMethod::kAuto, {"agents/skeptic_standoff.cc"}));
  out.computing_path.other = {{"ik", ffsm_path::ik_method_name(ffsm::IkMethod::kAuto)}};
  return out;
}

}  // namespace
}  // namespace proofline::agents

int main(int argc, char** argv) {
  using namespace proofline::agents;
  return run_agent(argc, argv, {"skeptic-standoff", kAgentVersion},
                   "skeptic-standoff: sigma_min(J), sigma_min(J+), sigma_min(Gamma), Gamma/arm "
                   "and |sin theta3| over the alpha grid, one variant per standoff x leg "
                   "(params: mass_law, legs, standoffs [{q_ref}], alpha).",
                   measure);
}
