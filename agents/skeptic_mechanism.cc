// skeptic-mechanism: is the mechanism the claim relies on there? Over mass laws ×
// base masses × standoffs × both legs, on src/ffsm (engine "ffsm", the default) or on
// the MuJoCo path (engine "mujoco") (agents/README.md):
//   com_translation_rows  engine mujoco only: max |v_cam − (J⊕ q̇)_v| over unit q̇, v_cam
//                      the camera's linear velocity MuJoCo reports with the base not
//                      rotating and translating so that the CoM stays still
//                      (mujoco_com_held.h). It fails if J⊕ = J − [R_eb; 0]·Jv_bar is not
//                      the CoM-held map every rebuild's Γ is built from;
//   com_rotation_rows  kept for the claim versions that name it, and it cannot fail: with
//                      ω_b = 0 the camera's angular velocity is J's rotation rows times q̇
//                      whatever the base translates by (a rigid-body identity; engine
//                      ffsm: rows 4–6 of the code's J⊕ − J, zero by construction);
//   jv_bar_ratio(α)    max ‖Jv_bar‖₂/‖J‖₂;
//   haircut(α)         min σ_min(Γ)/σ_min(J).
// Variants: the same three per leg.

#include <algorithm>
#include <cmath>
#include <limits>

#include "agents/common/agent_main.h"
#include "agents/common/computing_path.h"
#include "agents/common/configurations.h"
#include "agents/common/ffsm_path.h"
#include "agents/common/leg_measurement.h"
#include "agents/common/mujoco_com_held.h"
#include "agents/common/mujoco_fidelity.h"
#include "agents/common/mujoco_legs.h"
#include "agents/common/mujoco_sources.h"
#include "agents/common/result.h"
#include "src/common/error.h"
#include "src/ffsm/conditioning.h"

namespace proofline::agents {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The three quantities over a set of legs, per α.
struct Mechanism {
  explicit Mechanism(std::size_t points)
      : jv_bar_ratio(points, -1.0),
        haircut(points, std::numeric_limits<double>::infinity()),
        counted(points, 0) {}
  double com_rotation_rows = 0.0;
  double com_translation_rows = -1.0;  ///< engine mujoco only
  std::vector<double> jv_bar_ratio;
  std::vector<double> haircut;
  std::vector<int> counted;
  int failed = 0;

  void add(const ffsm::Model& scaled, const ffsm::JointVector& q, std::size_t point) {
    ffsm::Data data;
    const ffsm::Conditioning c =
        ffsm::evaluate_conditioning(scaled, data, ffsm::Pose::identity(), q);
    add_values((data.J_plus - data.J).bottomRows<3>().cwiseAbs().maxCoeff(), -1.0,
               c.norm_Jv_bar / c.norm_J, c.sigma_min_gamma / c.sigma_min_J, point);
  }

  void add_values(double rotation_rows, double translation_rows, double ratio, double cut,
                  std::size_t point) {
    com_rotation_rows = std::max(com_rotation_rows, rotation_rows);
    com_translation_rows = std::max(com_translation_rows, translation_rows);
    jv_bar_ratio[point] = std::max(jv_bar_ratio[point], ratio);
    haircut[point] = std::min(haircut[point], cut);
    ++counted[point];
  }

  nlohmann::json metrics(const std::vector<double>& alphas) const {
    std::vector<double> ratio = jv_bar_ratio;
    std::vector<double> cut = haircut;
    for (std::size_t i = 0; i < alphas.size(); ++i) {
      if (counted[i] == 0) ratio[i] = cut[i] = kNan;
    }
    nlohmann::json out = {{"com_rotation_rows", number_or_null(com_rotation_rows)},
                          {"jv_bar_ratio", series("alpha", alphas, ratio)},
                          {"haircut", series("alpha", alphas, cut)}};
    if (com_translation_rows >= 0.0) {
      out["com_translation_rows"] = number_or_null(com_translation_rows);
    }
    return out;
  }
};

struct Grid {
  std::vector<std::string> law_names;
  std::vector<double> base_masses;
  std::vector<JointAngles> standoffs;
  std::vector<double> alphas;
};

Measurement report(const Mechanism& all, const Mechanism& bend, const Mechanism& held,
                   const Grid& grid) {
  Measurement out;
  out.metrics = all.metrics(grid.alphas);
  out.variants.push_back({{"label", "fixed-bend leg"},
                          {"params", {{"leg", "fixed-bend"}}},
                          {"metrics", bend.metrics(grid.alphas)}});
  out.variants.push_back({{"label", "fixed-standoff leg"},
                          {"params", {{"leg", "fixed-standoff"}}},
                          {"metrics", held.metrics(grid.alphas)}});
  out.notes["grid"] = std::to_string(grid.law_names.size()) + " mass laws x " +
                      std::to_string(grid.base_masses.size()) + " base masses x " +
                      std::to_string(grid.standoffs.size()) + " standoffs x 2 legs x " +
                      std::to_string(grid.alphas.size()) + " alphas";
  out.notes["ik_failures"] = all.failed;
  return out;
}

// Engine mujoco: the MuJoCo path's scaled MJCF, legs and IK; com_rotation_rows physical.
Measurement measure_mujoco(const Job& job, const Grid& grid) {
  using namespace mujoco_path;
  MujocoArm live = live_arm(job);
  Mechanism all(grid.alphas.size()), bend(grid.alphas.size()), held(grid.alphas.size());
  double com_speed = 0.0;
  double fidelity = 0.0;
  for (const std::string& law : grid.law_names) {
    for (double base_mass : grid.base_masses) {
      ScaledArmOptions options;
      options.law = mass_law_exponents(law);
      options.base_mass = base_mass;
      MujocoFamily family = family_for_job(job, live, options);
      for (const JointAngles& standoff : grid.standoffs) {
        for (Leg leg_kind : {Leg::kFixedBend, Leg::kFixedStandoff}) {
          const LegMeasurement leg =
              leg_kind == Leg::kFixedBend
                  ? fixed_bend_leg(family, grid.alphas, standoff)
                  : fixed_standoff_leg(family, grid.alphas, live.evaluate(standoff).camera,
                                       standoff);
          Mechanism& own = leg_kind == Leg::kFixedBend ? bend : held;
          for (std::size_t i = 0; i < grid.alphas.size(); ++i) {
            if (!leg.ok[i]) {
              ++all.failed;
              ++own.failed;
              continue;
            }
            MujocoArm& arm = family.at(grid.alphas[i]);
            const ArmQuantities q = arm.evaluate(leg.q[i]);
            const ComHeldTwist physical = com_held_twists(arm, leg.q[i]);
            com_speed = std::max(com_speed, physical.com_speed);
            const double rotation =
                (physical.twists.bottomRows<3>() - q.J.bottomRows<3>()).cwiseAbs().maxCoeff();
            const double translation =
                (physical.twists.topRows<3>() - q.J_plus.topRows<3>()).cwiseAbs().maxCoeff();
            for (Mechanism* m : {&all, &own}) {
              m->add_values(rotation, translation, q.norm_Jv_bar / q.norm_J,
                            q.sigma_min_gamma / q.sigma_min_J, i);
            }
          }
        }
      }
      if (base_mass == grid.base_masses.front() && law == grid.law_names.front()) {
        // The base-mass override is compared only where it equals the live model's.
        ScaledArmOptions same;
        same.law = options.law;
        MujocoFamily unchanged = family_for_job(job, live, same);
        fidelity = max_quantity_difference(unchanged.at(1.0), live,
                                           check_configurations(grid.standoffs[0], job.seed()));
      }
    }
  }
  Measurement out = report(all, bend, held, grid);
  out.checks.push_back(fidelity_check(fidelity, 5, job.model_path()));
  out.notes["computing_path"] =
      "MuJoCo path (self-written scaled MJCF, mj_jacSite, mj_jacSubtreeCom, own DLS IK); "
      "com_rotation_rows and com_translation_rows physical: mj_objectVelocity of the camera "
      "with omega_b = 0 and the base velocity cancelling mj_subtreeVel's CoM velocity";
  out.notes["com_speed_left"] = com_speed;
  out.computing_path = computing_path_of(
      job, "MuJoCo (mj_jacSite, mj_jacSubtreeCom; mj_objectVelocity, mj_subtreeVel)",
      "params.alpha grid over mass laws x base masses x standoffs x both legs",
      "max |Jv_bar|/|J| and min Gamma/arm per alpha over the grid; max row differences",
      mujoco_path::computing_sources({"agents/skeptic_mechanism.cc", "agents/common/mujoco_ik.cc",
                                      "agents/common/mujoco_com_held.cc"}));
  out.computing_path.other = {{"ik", "own damped least squares on MuJoCo's J"}};
  return out;
}

Measurement measure(const Job& job) {
  const std::vector<std::string> law_names = job.string_list_param("mass_laws");
  const std::string engine = job.string_param("engine", "ffsm");
  if (engine != "ffsm" && engine != "mujoco") {
    job.fail_param("engine", "expected \"ffsm\" or \"mujoco\", found \"" + engine + "\"");
  }
  const std::vector<ffsm::MassLaw> laws = ffsm_path::mass_laws_param(job, "mass_laws");
  const std::vector<double> base_masses = job.positive_list_param("base_masses");
  const std::vector<JointAngles> standoffs = job.standoff_list_param("standoffs");
  const std::vector<double> alphas = job.positive_list_param("alpha");
  if (engine == "mujoco") {
    Measurement out = measure_mujoco(job, {law_names, base_masses, standoffs, alphas});
    out.notes["engine"] = engine;
    return out;
  }
  const ffsm::Model model = ffsm_path::load_job_model(job);
  const int elbow = ffsm_path::leg_elbow_joint(job, model);

  Mechanism all(alphas.size());
  Mechanism bend(alphas.size());
  Mechanism held(alphas.size());
  for (ffsm::MassLaw law : laws) {
    for (double base_mass : base_masses) {
      const ffsm::ScalingFamily family = ffsm_path::family_with_base_mass(job, law, base_mass);
      for (const JointAngles& standoff : standoffs) {
        for (Leg leg_kind : {Leg::kFixedBend, Leg::kFixedStandoff}) {
          const LegMeasurement leg =
              leg_kind == Leg::kFixedBend
                  ? ffsm_path::fixed_bend(model, family, alphas, standoff, elbow)
                  : ffsm_path::fixed_standoff(model, family, alphas, standoff,
                                              ffsm::IkMethod::kAuto, elbow);
          Mechanism& own = leg_kind == Leg::kFixedBend ? bend : held;
          for (std::size_t i = 0; i < alphas.size(); ++i) {
            if (!leg.ok[i]) {
              ++all.failed;
              ++own.failed;
              continue;
            }
            const ffsm::Model scaled = ffsm::scale(model, alphas[i], law, family.options);
            const ffsm::JointVector q = ffsm_path::joint_vector(leg.q[i]);
            all.add(scaled, q, i);
            own.add(scaled, q, i);
          }
        }
      }
    }
  }

  Measurement out = report(all, bend, held, {law_names, base_masses, standoffs, alphas});
  out.checks.push_back(ffsm_path::fidelity_check(
      model, laws, check_configurations(standoffs[0], job.seed()), job.model_path()));
  out.notes["computing_path"] =
      "src/ffsm (evaluate_conditioning: J_nu_e, J+, Jv_bar, Gamma; Jacobi SVD) on the "
      "fixed-bend and fixed-standoff legs (IK: closed form when UR, else numerical); "
      "com_rotation_rows structural (rows 4-6 of the code's J+ - J)";
  out.notes["engine"] = engine;
  out.computing_path = computing_path_of(
      job, "src/ffsm", "params.alpha grid over mass laws x base masses x standoffs x both legs",
      "max |Jv_bar|/|J| and min Gamma/arm per alpha over the grid",
      ffsm_path::computing_sources(ffsm::IkMethod::kAuto, {"agents/skeptic_mechanism.cc"}));
  out.computing_path.other = {{"ik", ffsm_path::ik_method_name(ffsm::IkMethod::kAuto)}};
  return out;
}

}  // namespace
}  // namespace proofline::agents

int main(int argc, char** argv) {
  using namespace proofline::agents;
  return run_agent(
      argc, argv, {"skeptic-mechanism", kAgentVersion},
      "skeptic-mechanism: com_rotation_rows = max |rows 4-6 of (J+ - J)|, "
      "jv_bar_ratio(alpha) = max |Jv_bar|/|J|, haircut(alpha) = min "
      "sigma_min(Gamma)/sigma_min(J) over mass laws x base masses x standoffs x "
      "both legs (params: mass_laws, base_masses, standoffs [{q_ref}], alpha, engine = ffsm | "
      "mujoco; with mujoco com_rotation_rows is measured physically).",
      measure);
}
