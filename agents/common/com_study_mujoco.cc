#include "agents/common/com_study_mujoco.h"

#include "agents/common/computing_path.h"
#include "agents/common/leg_measurement.h"
#include "agents/common/mujoco_fidelity.h"
#include "agents/common/mujoco_legs.h"
#include "agents/common/mujoco_sources.h"
#include "agents/common/result.h"

namespace proofline::agents::mujoco_path {

Measurement measure_com_cancellation(const Job& job) {
  const std::string law = job.string_param("mass_law");
  check_mass_law_name(law, job.origin(), job.param_path("mass_law"));
  const JointAngles q_ref = job.standoff_param("standoff");
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const Leg leg =
      parse_leg(job.string_param("leg", "fixed-bend"), job.origin(), job.param_path("leg"));

  MujocoArm live = live_arm(job);
  const CameraPose standoff = live.evaluate(q_ref).camera;

  ScaledArmOptions options;
  options.law = mass_law_exponents(law);
  MujocoFamily family = family_for_job(job, live, options);
  const LegMeasurement bend = fixed_bend_leg(family, alphas, q_ref);
  const LegMeasurement held = fixed_standoff_leg(family, alphas, standoff, q_ref);

  Measurement out;
  add_leg_metrics(out.metrics, leg == Leg::kFixedBend ? bend : held, "");
  add_leg_metrics(out.metrics, held, "standoff_");

  MujocoArm& mine = family.at(1.0);
  const std::vector<JointAngles> configurations = check_configurations(q_ref, job.seed());
  out.checks.push_back(fidelity_check(max_quantity_difference(mine, live, configurations),
                                      static_cast<int>(configurations.size()), job.model_path()));

  const Matrix3x6 by_jacobian = mine.evaluate(q_ref).Jv_bar;
  const Matrix3x6 by_mass_matrix = mine.com_jacobian_from_mass_matrix(q_ref);
  out.notes = {
      {"computing_path",
       "MuJoCo (mj_kinematics, mj_comPos, mj_jacSite, mj_jacSubtreeCom) on a self-written "
       "scaled MJCF; own damped least squares IK; Eigen JacobiSVD"},
      {"mass_law", law},
      {"scaling", family.method()},
      {"ik", "numerical: own damped least squares on MuJoCo's J (any model)"},
      {"leg", leg_name(leg)},
      {"jv_bar_mass_matrix_difference", (by_jacobian - by_mass_matrix).cwiseAbs().maxCoeff()},
      {"fixed_bend", leg_notes(bend)},
      {"fixed_standoff", leg_notes(held)}};
  if (!held.all_ok()) out.notes["warning"] = "IK failed at some alpha: those points are null";
  out.computing_path = computing_path_of(
      job, "MuJoCo (mj_jacSite, mj_jacSubtreeCom on a self-written scaled MJCF)",
      "params.alpha grid (" + std::to_string(alphas.size()) +
          " points), both legs at each; fixed-standoff by continuation in steps <= 0.25",
      "none: one value per alpha",
      computing_sources({"agents/common/com_study_mujoco.cc", "agents/common/mujoco_ik.cc"}));
  out.computing_path.other = {{"ik", "own damped least squares on MuJoCo's J"}};
  return out;
}

}  // namespace proofline::agents::mujoco_path
