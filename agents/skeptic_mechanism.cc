// skeptic-mechanism: is the mechanism the claim relies on there? Over mass laws ×
// base masses × standoffs × both legs, on src/ffsm (agents/README.md):
//   com_rotation_rows  max |rows 4–6 of (J⊕ − J_nu_e)| (the CoM correction must touch
//                      only the translation rows);
//   jv_bar_ratio(α)    max ‖Jv_bar‖₂/‖J‖₂;
//   haircut(α)         min σ_min(Γ)/σ_min(J).
// Variants: the same three per leg.

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/agent_main.h"
#include "common/configurations.h"
#include "common/ffsm_path.h"
#include "common/leg_measurement.h"
#include "common/result.h"
#include "ffsm/conditioning.h"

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
  std::vector<double> jv_bar_ratio;
  std::vector<double> haircut;
  std::vector<int> counted;
  int failed = 0;

  void add(const ffsm::Model& scaled, const ffsm::JointVector& q, std::size_t point) {
    ffsm::Data data;
    const ffsm::Conditioning c =
        ffsm::evaluate_conditioning(scaled, data, ffsm::Pose::identity(), q);
    com_rotation_rows =
        std::max(com_rotation_rows, (data.J_plus - data.J).bottomRows<3>().cwiseAbs().maxCoeff());
    jv_bar_ratio[point] = std::max(jv_bar_ratio[point], c.norm_Jv_bar / c.norm_J);
    haircut[point] = std::min(haircut[point], c.sigma_min_gamma / c.sigma_min_J);
    ++counted[point];
  }

  nlohmann::json metrics(const std::vector<double>& alphas) const {
    std::vector<double> ratio = jv_bar_ratio;
    std::vector<double> cut = haircut;
    for (std::size_t i = 0; i < alphas.size(); ++i) {
      if (counted[i] == 0) ratio[i] = cut[i] = kNan;
    }
    return {{"com_rotation_rows", number_or_null(com_rotation_rows)},
            {"jv_bar_ratio", series("alpha", alphas, ratio)},
            {"haircut", series("alpha", alphas, cut)}};
  }
};

Measurement measure(const Job& job) {
  std::vector<ffsm::MassLaw> laws;
  const std::vector<std::string> law_names = job.string_list_param("mass_laws");
  for (std::size_t i = 0; i < law_names.size(); ++i) {
    laws.push_back(
        ffsm_path::parse_law(law_names[i], job, "$.params.mass_laws[" + std::to_string(i) + "]"));
  }
  const std::vector<double> base_masses = job.positive_list_param("base_masses");
  const std::vector<JointAngles> standoffs = job.standoff_list_param("standoffs");
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const ffsm::Model model = ffsm_path::load_job_model(job);

  Mechanism all(alphas.size());
  Mechanism bend(alphas.size());
  Mechanism held(alphas.size());
  for (ffsm::MassLaw law : laws) {
    for (double base_mass : base_masses) {
      ffsm::ScalingFamily family;
      family.mass_law = law;
      family.options.base_mass = base_mass;
      for (const JointAngles& standoff : standoffs) {
        for (Leg leg_kind : {Leg::kFixedBend, Leg::kFixedStandoff}) {
          const LegMeasurement leg =
              leg_kind == Leg::kFixedBend
                  ? ffsm_path::fixed_bend(model, family, alphas, standoff)
                  : ffsm_path::fixed_standoff(model, family, alphas, standoff,
                                              ffsm::IkMethod::kAuto);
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

  Measurement out;
  out.metrics = all.metrics(alphas);
  out.variants.push_back({{"label", "fixed-bend leg"},
                          {"params", {{"leg", "fixed-bend"}}},
                          {"metrics", bend.metrics(alphas)}});
  out.variants.push_back({{"label", "fixed-standoff leg"},
                          {"params", {{"leg", "fixed-standoff"}}},
                          {"metrics", held.metrics(alphas)}});
  out.checks.push_back(ffsm_path::fidelity_check(
      model, laws, check_configurations(standoffs[0], job.seed()), job.model_path()));
  out.notes = {
      {"computing_path",
       "src/ffsm (evaluate_conditioning: J_nu_e, J+, Jv_bar, Gamma; Jacobi SVD) on the "
       "fixed-bend and fixed-standoff legs (IK: closed form when UR, else numerical)"},
      {"grid", std::to_string(laws.size()) + " mass laws x " + std::to_string(base_masses.size()) +
                   " base masses x " + std::to_string(standoffs.size()) + " standoffs x 2 legs x " +
                   std::to_string(alphas.size()) + " alphas"},
      {"ik_failures", all.failed}};
  return out;
}

}  // namespace
}  // namespace proofline::agents

int main(int argc, char** argv) {
  using namespace proofline::agents;
  return run_agent(argc, argv, {"skeptic-mechanism", kAgentVersion},
                   "skeptic-mechanism: com_rotation_rows = max |rows 4-6 of (J+ - J)|, "
                   "jv_bar_ratio(alpha) = max |Jv_bar|/|J|, haircut(alpha) = min "
                   "sigma_min(Gamma)/sigma_min(J) over mass laws x base masses x standoffs x "
                   "both legs (params: mass_laws, base_masses, standoffs [{q_ref}], alpha).",
                   measure);
}
