#include "agents/common/ffsm_path.h"

#include <algorithm>
#include <cmath>

#include "agents/common/mujoco_arm.h"
#include "agents/common/mujoco_scaled_model.h"
#include "agents/common/result.h"
#include "src/common/error.h"
#include "src/ffsm/conditioning.h"
#include "src/ffsm/free_flyer.h"
#include "src/ffsm/kinematics.h"
#include "src/ffsm/mjcf_loader.h"
#include "src/ffsm/ur_ik.h"

namespace proofline::agents::ffsm_path {

ffsm::JointVector joint_vector(const JointAngles& q) {
  ffsm::JointVector v(static_cast<int>(q.size()));
  for (int i = 0; i < v.size(); ++i) v[i] = q[i];
  return v;
}

JointAngles joint_angles(const ffsm::JointVector& q) {
  JointAngles a(q.size());
  for (int i = 0; i < q.size(); ++i) a[i] = q[i];
  return a;
}

ffsm::MassLaw parse_law(const std::string& name, const Job& job, const JsonPath& path) {
  check_mass_law_name(name, job.origin(), path);
  return *ffsm::parse_mass_law(name);
}

ffsm::MassLaw mass_law_param(const Job& job, const std::string& key) {
  return parse_law(job.string_param(key), job, job.param_path(key));
}

std::vector<ffsm::MassLaw> mass_laws_param(const Job& job, const std::string& key) {
  const std::vector<std::string> names = job.string_list_param(key);
  std::vector<ffsm::MassLaw> laws;
  for (std::size_t i = 0; i < names.size(); ++i) {
    laws.push_back(parse_law(names[i], job, job.param_path(key).index(i)));
  }
  return laws;
}

ffsm::Model load_job_model(const Job& job) {
  try {
    ffsm::Model model = ffsm::load_model(job.model_path(), job.string_param("frame", "cam"));
    check_posture_lengths(job, model.joints());
    return model;
  } catch (const std::invalid_argument& error) {
    throw InputError(job.origin() + ": $.model_path: " + error.what());
  }
}

ffsm::ScaleOptions scale_options(const Job& job) {
  ffsm::ScaleOptions options;
  if (!job.has("scaled_links")) return options;
  const mujoco_path::MujocoArm live = mujoco_path::live_arm(job);
  options.scaled_links = mujoco_path::scaled_links_of(job, live);
  return options;
}

ffsm::ScalingFamily family_with_base_mass(const Job& job, ffsm::MassLaw law, double base_mass) {
  ffsm::ScalingFamily family;
  family.mass_law = law;
  family.options = scale_options(job);
  family.options.base_mass = base_mass;
  return family;
}

LegMeasurement from_leg_series(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                               const ffsm::LegSeries& series) {
  LegMeasurement leg;
  ffsm::Data data;
  for (std::size_t i = 0; i < series.alpha.size(); ++i) {
    ffsm::Conditioning c;
    if (series.ok[i]) {
      const ffsm::Model scaled =
          ffsm::scale(model, series.alpha[i], family.mass_law, family.options);
      c = ffsm::evaluate_conditioning(scaled, data, ffsm::Pose::identity(), series.q[i]);
    }
    leg.add(series.alpha[i], series.ok[i], series.note[i], joint_angles(series.q[i]),
            series.abs_sin_theta3[i], c.sigma_min_J, c.sigma_min_J_plus, c.sigma_min_gamma);
  }
  return leg;
}

int leg_elbow_joint(const Job& job, const ffsm::Model& model) {
  if (!job.has("elbow_joint") && model.joints() < 3) return 0;
  return elbow_joint_index(job, model.joint_names);
}

LegMeasurement fixed_bend(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                          const std::vector<double>& alphas, const JointAngles& q, int elbow) {
  ffsm::FixedBendParameters parameters;
  parameters.elbow_joint = elbow;
  parameters.family = family;
  parameters.alphas = alphas;
  parameters.q = joint_vector(q);
  return from_leg_series(model, family, ffsm::fixed_bend_leg(model, parameters));
}

LegMeasurement fixed_standoff(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                              const std::vector<double>& alphas, const JointAngles& q_ref,
                              ffsm::IkMethod method, int elbow) {
  ffsm::FixedStandoffParameters parameters;
  parameters.elbow_joint = elbow;
  parameters.family = family;
  parameters.alphas = alphas;
  parameters.reference = joint_vector(q_ref);
  parameters.standoff = ffsm::standoff_of(model, parameters.reference);
  parameters.method = method;
  return from_leg_series(model, family, ffsm::fixed_standoff_leg(model, parameters));
}

double max_quantity_difference(const ffsm::Model& mine, const ffsm::Model& live,
                               const std::vector<JointAngles>& configurations) {
  ffsm::Data a;
  ffsm::Data b;
  double difference = std::abs(mine.total_mass() - live.total_mass());
  for (const JointAngles& angles : configurations) {
    const ffsm::JointVector q = joint_vector(angles);
    const ffsm::Conditioning ca = ffsm::evaluate_conditioning(mine, a, ffsm::Pose::identity(), q);
    const ffsm::Conditioning cb = ffsm::evaluate_conditioning(live, b, ffsm::Pose::identity(), q);
    difference = std::max(
        {difference, (a.J - b.J).cwiseAbs().maxCoeff(), (a.Jv_bar - b.Jv_bar).cwiseAbs().maxCoeff(),
         (a.J_plus - b.J_plus).cwiseAbs().maxCoeff(), (a.gamma - b.gamma).cwiseAbs().maxCoeff(),
         std::abs(ca.sigma_min_J - cb.sigma_min_J),
         std::abs(ca.sigma_min_J_plus - cb.sigma_min_J_plus),
         std::abs(ca.sigma_min_gamma - cb.sigma_min_gamma)});
  }
  return difference;
}

nlohmann::json fidelity_check(const ffsm::Model& model, const std::vector<ffsm::MassLaw>& laws,
                              const std::vector<JointAngles>& configurations,
                              const std::string& live_model, double tolerance) {
  // The live model loaded independently: the job's file compiled by MuJoCo, its
  // quantities from MuJoCo's own Jacobians and mass matrix (agents/common/mujoco_*).
  mujoco_path::MujocoArm live(mujoco_path::compile_mjcf_file(live_model), live_model,
                              model.frame_name);
  double difference = 0.0;
  double star_difference = 0.0;
  std::string law_names;
  for (ffsm::MassLaw law : laws) {
    const ffsm::Model mine = ffsm::scale(model, 1.0, law);
    difference = std::max(
        difference, std::abs(mine.total_mass() - live.model().body_subtreemass[live.base_body()]));
    ffsm::Data data;
    for (const JointAngles& angles : configurations) {
      const ffsm::Conditioning c =
          ffsm::evaluate_conditioning(mine, data, ffsm::Pose::identity(), joint_vector(angles));
      const mujoco_path::ArmQuantities b = live.evaluate(angles);
      difference = std::max({difference, (data.J - b.J).cwiseAbs().maxCoeff(),
                             (data.Jv_bar - b.Jv_bar).cwiseAbs().maxCoeff(),
                             (data.J_plus - b.J_plus).cwiseAbs().maxCoeff(),
                             (data.gamma - b.gamma).cwiseAbs().maxCoeff(),
                             std::abs(c.sigma_min_J - b.sigma_min_J),
                             std::abs(c.sigma_min_J_plus - b.sigma_min_J_plus),
                             std::abs(c.sigma_min_gamma - b.sigma_min_gamma)});
      star_difference = std::max(
          star_difference, (data.J_star - live.generalized_jacobian(angles)).cwiseAbs().maxCoeff());
    }
    law_names += (law_names.empty() ? "" : ", ") + ffsm::mass_law_name(law);
  }
  const double star_tolerance = 1e-10;  // J* solves with H_b: a few digits less than J
  return check(
      "at alpha = 1 my model's quantities equal the live model's, loaded through MuJoCo, to " +
          short_number(tolerance) + " (J* to " + short_number(star_tolerance) + ")",
      difference <= tolerance && star_difference <= star_tolerance,
      "ffsm::scale(model, 1, law) for " + law_names + " through src/ffsm vs " + live_model +
          " compiled by MuJoCo (mj_jacSite, mj_jacSubtreeCom, mj_fullM): max |difference| of J, "
          "Jv_bar, J+, Gamma, sigma_min and total mass " +
          short_number(difference) + ", of J* " + short_number(star_difference) + " over " +
          std::to_string(configurations.size()) + " configurations");
}

ffsm::IkMethod ik_for_model(const ffsm::Model& model, ffsm::IkMethod requested) {
  if (requested != ffsm::IkMethod::kClosedForm) return requested;
  return ffsm::ur_geometry_from_model(model).ok ? requested : ffsm::IkMethod::kNumerical;
}

const char* ik_method_name(ffsm::IkMethod method) {
  switch (method) {
    case ffsm::IkMethod::kAuto:
      return "closed form when the model is a UR arm, else numerical (src/ffsm)";
    case ffsm::IkMethod::kClosedForm:
      return "closed-form UR IK, nearest branch (src/ffsm ur_ik.h)";
    case ffsm::IkMethod::kNumerical:
      return "damped least squares seeded from the previous point (src/ffsm ik.h)";
  }
  return "";
}

std::vector<std::string> computing_sources(ffsm::IkMethod ik, std::vector<std::string> extra) {
  std::vector<std::string> files = {
      "agents/common/ffsm_path.cc", "agents/common/leg_measurement.cc", "src/ffsm/mjcf_loader.cc",
      "src/ffsm/scaling.cc",        "src/ffsm/kinematics.cc",           "src/ffsm/free_flyer.cc",
      "src/ffsm/dynamics.cc",       "src/ffsm/conditioning.cc",         "src/ffsm/studies.cc"};
  if (ik != ffsm::IkMethod::kNumerical) files.push_back("src/ffsm/ur_ik.cc");
  if (ik != ffsm::IkMethod::kClosedForm) files.push_back("src/ffsm/ik.cc");
  files.insert(files.end(), extra.begin(), extra.end());
  return files;
}

}  // namespace proofline::agents::ffsm_path
