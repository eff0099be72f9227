// The ffsm engine of ffsm-study: src/ffsm's studies.h, σ_min by Jacobi SVD.

#include <algorithm>
#include <cmath>

#include "common/configurations.h"
#include "common/ffsm_path.h"
#include "common/input_error.h"
#include "common/leg_measurement.h"
#include "ffsm/studies.h"
#include "ffsm_study/study.h"

namespace proofline::agents::study {
namespace {

constexpr double kDegree = M_PI / 180.0;

Measurement neutral(const Job& job, const ffsm::Model& model) {
  ffsm::NeutralScanParameters parameters;
  parameters.alphas = job.positive_list_param("alpha");
  parameters.laws.clear();
  const std::vector<std::string> names = job.string_list_param("mass_laws");
  for (std::size_t i = 0; i < names.size(); ++i) {
    parameters.laws.push_back(
        ffsm_path::parse_law(names[i], job, "$.params.mass_laws[" + std::to_string(i) + "]"));
  }
  const ffsm::NeutralScan scan = ffsm::neutral_scan(model, parameters);
  Measurement out;
  for (ffsm::MassLaw law : parameters.laws) {
    std::vector<double> alpha, sigma_gamma, sigma_arm;
    for (std::size_t i = 0; i < scan.law.size(); ++i) {
      if (scan.law[i] != law) continue;
      alpha.push_back(scan.alpha[i]);
      sigma_gamma.push_back(scan.sigma_min_gamma[i]);
      sigma_arm.push_back(scan.sigma_min_J[i]);
    }
    out.metrics["neutral_sigma_gamma_" + ffsm::mass_law_name(law)] =
        series("alpha", alpha, sigma_gamma);
    out.metrics["neutral_sigma_arm_" + ffsm::mass_law_name(law)] =
        series("alpha", alpha, sigma_arm);
  }
  out.checks.push_back(ffsm_path::fidelity_check(
      model, parameters.laws, check_configurations(JointAngles{}, job.seed()), job.model_path()));
  out.notes["computing_path"] = "src/ffsm neutral_scan (evaluate_conditioning, Jacobi SVD), q = 0";
  return out;
}

Measurement determinant(const Job& job, const ffsm::Model& model) {
  ffsm::DeterminantParameters parameters;
  parameters.alphas = job.positive_list_param("alpha");
  parameters.samples = job.positive_int_param("samples", 200);
  parameters.seed = job.seed();
  parameters.family.mass_law = *ffsm::parse_mass_law(study_mass_law(job));
  const ffsm::DeterminantFactors fit = ffsm::determinant_factors(model, parameters);
  std::vector<double> error;
  for (std::size_t i = 0; i < fit.alpha.size(); ++i) {
    error.push_back(std::max(std::abs(fit.coefficient_c23[i] - fit.expected_c23[i]),
                             std::abs(fit.coefficient_s234[i] - fit.expected_s234[i])));
  }
  Measurement out;
  out.metrics["det_fit_residual"] = series("alpha", fit.alpha, fit.relative_residual);
  out.metrics["coefficient_error"] = series("alpha", fit.alpha, error);
  out.metrics["det_constant"] = series("alpha", fit.alpha, fit.constant);
  out.metrics["det_constant_expected"] = series("alpha", fit.alpha, fit.expected_constant);
  out.metrics["reach_c23"] = series("alpha", fit.alpha, fit.coefficient_c23);
  out.metrics["reach_s234"] = series("alpha", fit.alpha, fit.coefficient_s234);
  out.checks.push_back(ffsm_path::fidelity_check(model, {parameters.family.mass_law},
                                                 check_configurations(JointAngles{}, job.seed()),
                                                 job.model_path()));
  out.notes["computing_path"] =
      "src/ffsm determinant_factors (det of the LOCAL camera Jacobian, column-pivoted QR fit)";
  out.notes["samples_used"] = fit.samples_used;
  out.notes["expected"] = "reach coefficients A3/A2 and D5/A2 with the signed DH lengths";
  return out;
}

Measurement elbow(const Job& job, const ffsm::Model& model) {
  const ElbowGrid grid = elbow_grid(job);
  ffsm::ElbowSweepParameters parameters;
  parameters.q = ffsm_path::joint_vector(grid.posture);
  for (double degrees : grid.theta3_deg) parameters.theta3.push_back(degrees * kDegree);
  parameters.sigma_floor = grid.floor;
  const ffsm::ElbowSweep sweep = ffsm::elbow_sweep(model, parameters);
  Measurement out;
  out.metrics["elbow_ratio"] = series("theta3_deg", grid.theta3_deg, sweep.ratio);
  out.metrics["theta3_floor_deg"] = number_or_null(sweep.abs_theta3_floor / kDegree);
  out.metrics["theta3_floor_positive_deg"] = number_or_null(sweep.theta3_floor_positive / kDegree);
  out.metrics["theta3_floor_negative_deg"] = number_or_null(sweep.theta3_floor_negative / kDegree);
  out.metrics["elbow_sigma_arm"] = series("theta3_deg", grid.theta3_deg, sweep.sigma_min_J);
  out.notes["computing_path"] =
      "src/ffsm elbow_sweep on the job's model; theta3_floor_deg = max(theta3 > 0, -theta3 < 0) "
      "where sigma_min(J) first reaches the floor outward from 0 (bisection on sigma_min)";
  return out;
}

Measurement overfold(const Job& job, const ffsm::Model& model) {
  const JointAngles q_ref = job.standoff_param("standoff");
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const std::string ik = job.string_param("ik", "closed-form");
  ffsm::IkMethod method;
  if (ik == "closed-form") {
    method = ffsm::IkMethod::kClosedForm;
  } else if (ik == "numerical") {
    method = ffsm::IkMethod::kNumerical;
  } else {
    throw InputError(job.origin() +
                     ": $.params.ik: expected \"closed-form\" or \"numerical\", "
                     "found \"" +
                     ik + "\"");
  }
  ffsm::ScalingFamily family;
  family.mass_law = *ffsm::parse_mass_law(study_mass_law(job));
  const LegMeasurement leg = ffsm_path::fixed_standoff(model, family, alphas, q_ref, method);
  Measurement out;
  add_leg_metrics(out.metrics, leg, "standoff_");
  out.checks.push_back(ffsm_path::fidelity_check(
      model, {family.mass_law}, check_configurations(q_ref, job.seed()), job.model_path()));
  out.notes["computing_path"] = "src/ffsm fixed_standoff_leg";
  out.notes["ik"] = ffsm_path::ik_method_name(method);
  out.notes["fixed_standoff"] = leg_notes(leg);
  if (!leg.all_ok()) out.notes["warning"] = "IK failed at some alpha: those points are null";
  return out;
}

}  // namespace

Measurement measure_ffsm(const Job& job, Study study) {
  const ffsm::Model model = ffsm_path::load_job_model(job);
  switch (study) {
    case Study::kNeutral:
      return neutral(job, model);
    case Study::kDeterminant:
      return determinant(job, model);
    case Study::kElbow:
      return elbow(job, model);
    case Study::kOverfold:
      return overfold(job, model);
  }
  return {};
}

}  // namespace proofline::agents::study
