#include "agents/common/com_study_ffsm.h"

#include "agents/common/computing_path.h"
#include "agents/common/configurations.h"
#include "agents/common/ffsm_differences.h"
#include "agents/common/ffsm_path.h"
#include "agents/common/leg_measurement.h"
#include "src/common/error.h"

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
  LegMeasurement bend = fixed_bend(model, family, alphas, q_ref, elbow);
  LegMeasurement held = fixed_standoff(model, family, alphas, q_ref, ik, elbow);
  if (assumptions.difference_jacobians) {
    bend = with_difference_sigmas(model, family, bend);
    held = with_difference_sigmas(model, family, held);
  }

  Measurement out;
  add_leg_metrics(out.metrics, leg == Leg::kFixedBend ? bend : held, "");
  add_leg_metrics(out.metrics, held, "standoff_");
  out.checks.push_back(fidelity_check(model, {assumptions.mass_law},
                                      check_configurations(q_ref, job.seed()), job.model_path()));
  out.notes = {{"computing_path",
                assumptions.difference_jacobians
                    ? "src/ffsm (scale, fixed_bend_leg, fixed_standoff_leg for q); sigma_min "
                      "from central differences of forward_kinematics and center_of_mass, "
                      "BDCSVD (ffsm_differences.cc)"
                    : "src/ffsm (scale, fixed_bend_leg, fixed_standoff_leg; sigma_min by "
                      "evaluate_conditioning, Jacobi SVD)"},
               {"mass_law", own_law},
               {"ik", ik_method_name(ik)},
               {"leg", leg_name(leg)},
               {"fixed_bend", leg_notes(bend)},
               {"fixed_standoff", leg_notes(held)}};
  if (!held.all_ok()) out.notes["warning"] = "IK failed at some alpha: those points are null";
  const std::string sampling =
      "params.alpha grid (" + std::to_string(alphas.size()) + " points), both legs at each";
  if (assumptions.difference_jacobians) {
    // The files that turn the job into its numbers: the model, the scaling, the legs'
    // joint angles (studies.cc with its IK) and the differences; no analytic Jacobian.
    std::vector<std::string> sources = {
        "agents/common/com_study_ffsm.cc", "agents/common/ffsm_differences.cc",
        "agents/common/ffsm_path.cc",      "agents/common/leg_measurement.cc",
        "src/ffsm/mjcf_loader.cc",         "src/ffsm/scaling.cc",
        "src/ffsm/kinematics.cc",          "src/ffsm/studies.cc"};
    if (ik != ffsm::IkMethod::kNumerical) sources.push_back("src/ffsm/ur_ik.cc");
    if (ik != ffsm::IkMethod::kClosedForm) sources.push_back("src/ffsm/ik.cc");
    out.computing_path = computing_path_of(
        job,
        "src/ffsm forward kinematics and centre of mass; J, Jv_bar by central differences, "
        "J+ and Gamma assembled in ffsm_differences.cc, Eigen BDCSVD",
        sampling, "none: one value per alpha", sources);
  } else {
    out.computing_path =
        computing_path_of(job, "src/ffsm", sampling, "none: one value per alpha",
                          computing_sources(ik, {"agents/common/com_study_ffsm.cc"}));
  }
  out.computing_path.mass_law = own_law;
  out.computing_path.other = {{"ik", ik_method_name(ik)}};
  return out;
}

}  // namespace proofline::agents::ffsm_path
