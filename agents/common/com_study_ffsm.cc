#include "agents/common/com_study_ffsm.h"

#include "agents/common/computing_path.h"
#include "agents/common/configurations.h"
#include "agents/common/ffsm_path.h"
#include "agents/common/leg_measurement.h"
#include "src/common/input_error.h"

namespace proofline::agents::ffsm_path {

Measurement measure_com_cancellation(const Job& job, const RebuildAssumptions& assumptions,
                                     const std::string& agent_name) {
  const std::string own_law = ffsm::mass_law_name(assumptions.mass_law);
  if (job.has("mass_law")) {
    const ffsm::MassLaw asked = mass_law_param(job, "mass_law");
    if (asked != assumptions.mass_law) {
      job.fail_param("mass_law", "expected \"" + own_law + "\" (" + agent_name + " assumes the " +
                                     own_law + " mass law), found \"" + ffsm::mass_law_name(asked) +
                                     "\"");
    }
  }
  const JointAngles q_ref = job.standoff_param("standoff");
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const Leg leg =
      parse_leg(job.string_param("leg", "fixed-bend"), job.origin(), job.param_path("leg"));

  const ffsm::Model model = load_job_model(job);
  ffsm::ScalingFamily family;
  family.mass_law = assumptions.mass_law;
  family.options = scale_options(job);
  const ffsm::IkMethod ik = ik_for_model(model, assumptions.ik);
  const int elbow = leg_elbow_joint(job, model);
  const LegMeasurement bend = fixed_bend(model, family, alphas, q_ref, elbow);
  const LegMeasurement held = fixed_standoff(model, family, alphas, q_ref, ik, elbow);

  Measurement out;
  add_leg_metrics(out.metrics, leg == Leg::kFixedBend ? bend : held, "");
  add_leg_metrics(out.metrics, held, "standoff_");
  out.checks.push_back(fidelity_check(model, {assumptions.mass_law},
                                      check_configurations(q_ref, job.seed()), job.model_path()));
  out.notes = {{"computing_path",
                "src/ffsm (scale, fixed_bend_leg, fixed_standoff_leg; sigma_min by "
                "evaluate_conditioning, Jacobi SVD)"},
               {"mass_law", own_law},
               {"ik", ik_method_name(ik)},
               {"leg", leg_name(leg)},
               {"fixed_bend", leg_notes(bend)},
               {"fixed_standoff", leg_notes(held)}};
  if (!held.all_ok()) out.notes["warning"] = "IK failed at some alpha: those points are null";
  out.computing_path = computing_path_of(
      job, "src/ffsm",
      "params.alpha grid (" + std::to_string(alphas.size()) + " points), both legs at each",
      "none: one value per alpha", computing_sources(ik, {"agents/common/com_study_ffsm.cc"}));
  out.computing_path.mass_law = own_law;
  out.computing_path.other = {{"ik", ik_method_name(ik)}};
  return out;
}

}  // namespace proofline::agents::ffsm_path
