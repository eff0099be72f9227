// The ffsm engine of ffsm-study: src/ffsm's studies.h, σ_min by Jacobi SVD.

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "agents/common/configurations.h"
#include "agents/common/ffsm_path.h"
#include "agents/common/leg_measurement.h"
#include "agents/ffsm_study/grid.h"
#include "agents/ffsm_study/journal_studies.h"
#include "agents/ffsm_study/study.h"
#include "src/common/angles.h"
#include "src/common/input_error.h"
#include "src/ffsm/conditioning.h"
#include "src/ffsm/studies.h"
#include "src/ffsm/ur_dh.h"

namespace proofline::agents::study {
namespace {

Measurement neutral(const Job& job, const ffsm::Model& model) {
  ffsm::NeutralStudyParameters parameters;
  parameters.alphas = job.positive_list_param("alpha");
  parameters.options = ffsm_path::scale_options(job);
  parameters.laws = ffsm_path::mass_laws_param(job, "mass_laws");
  const ffsm::NeutralStudy scan = ffsm::neutral_study(model, parameters);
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
      model, parameters.laws, check_configurations(JointAngles(model.joints(), 0.0), job.seed()),
      job.model_path()));
  out.notes["computing_path"] = "src/ffsm neutral_study (evaluate_conditioning, Jacobi SVD), q = 0";
  return out;
}

// determinant_factors' fit for a model with no DH table: det J/(s3·s5) on (c2, c23,
// s234) over the same samples, expected values NaN.
ffsm::DeterminantFactors determinant_fit_any_model(const ffsm::Model& model,
                                                   const ffsm::DeterminantParameters& p) {
  ffsm::DeterminantFactors fit;
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  for (double alpha : p.alphas) {
    const ffsm::Model scaled = ffsm::scale(model, alpha, p.family.mass_law, p.family.options);
    std::mt19937_64 generator(p.seed);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    Eigen::MatrixXd x(p.samples, 3);
    Eigen::VectorXd y(p.samples);
    int used = 0;
    ffsm::Data data;
    for (int s = 0; s < p.samples; ++s) {
      ffsm::JointVector q(6);
      for (int k = 0; k < 6; ++k) q[k] = angle(generator);
      const double s3_s5 = std::sin(q[2]) * std::sin(q[4]);
      if (std::abs(s3_s5) < p.min_abs_s3_s5) continue;
      x.row(used) << std::cos(q[1]), std::cos(q[1] + q[2]), std::sin(q[1] + q[2] + q[3]);
      y[used] = *ffsm::evaluate_conditioning(scaled, data, ffsm::Pose::identity(), q).det_J / s3_s5;
      ++used;
    }
    const Eigen::MatrixXd xs = x.topRows(used);
    const Eigen::VectorXd ys = y.head(used);
    const Eigen::Vector3d beta = xs.colPivHouseholderQr().solve(ys);
    fit.alpha.push_back(alpha);
    fit.relative_residual.push_back((xs * beta - ys).norm() / ys.norm());
    fit.constant.push_back(beta[0]);
    fit.coefficient_c23.push_back(beta[1] / beta[0]);
    fit.coefficient_s234.push_back(beta[2] / beta[0]);
    fit.expected_constant.push_back(kNan);
    fit.expected_c23.push_back(kNan);
    fit.expected_s234.push_back(kNan);
    fit.samples_used.push_back(used);
  }
  return fit;
}

Measurement determinant(const Job& job, const ffsm::Model& model) {
  ffsm::DeterminantParameters parameters;
  parameters.alphas = job.positive_list_param("alpha");
  parameters.samples = job.positive_int_param("samples", 200);
  parameters.seed = job.seed();
  parameters.family.mass_law = *ffsm::parse_mass_law(study_mass_law(job));
  parameters.family.options = ffsm_path::scale_options(job);
  ffsm::DeterminantFactors fit;
  bool dh_form = true;
  try {
    fit = ffsm::determinant_factors(model, parameters);
  } catch (const std::invalid_argument&) {
    dh_form = false;  // no DH table: the same fit here, with no expected coefficients
    fit = determinant_fit_any_model(model, parameters);
  }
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
  out.checks.push_back(ffsm_path::fidelity_check(
      model, {parameters.family.mass_law},
      check_configurations(JointAngles(model.joints(), 0.0), job.seed()), job.model_path()));
  out.notes["computing_path"] =
      "src/ffsm determinant_factors (det of the LOCAL camera Jacobian, column-pivoted QR fit)";
  out.notes["samples_used"] = fit.samples_used;
  out.notes["expected"] =
      dh_form ? "reach coefficients A3/A2 and D5/A2 with the signed DH lengths"
              : "none: the model is not in DH form, so A2, A3, D5 are undefined (null)";
  return out;
}

Measurement elbow(const Job& job, const ffsm::Model& model) {
  const ElbowGrid grid = elbow_grid(job);
  ffsm::ElbowStudyParameters parameters;
  parameters.q = ffsm_path::joint_vector(grid.posture);
  for (double degrees : grid.theta3_deg) parameters.theta3.push_back(degrees * kDegree);
  parameters.sigma_floor = grid.floor;
  parameters.elbow_joint = elbow_joint_index(job, model.joint_names);
  const ffsm::ElbowStudy sweep = ffsm::elbow_study(model, parameters);
  Measurement out;
  out.metrics["elbow_ratio"] = series("theta3_deg", grid.theta3_deg, sweep.ratio);
  out.metrics["theta3_floor_deg"] = number_or_null(sweep.abs_theta3_floor / kDegree);
  out.metrics["theta3_floor_positive_deg"] = number_or_null(sweep.theta3_floor_positive / kDegree);
  out.metrics["theta3_floor_negative_deg"] = number_or_null(sweep.theta3_floor_negative / kDegree);
  out.metrics["elbow_sigma_arm"] = series("theta3_deg", grid.theta3_deg, sweep.sigma_min_J);
  out.notes["computing_path"] =
      "src/ffsm elbow_study on the job's model; theta3_floor_deg = max(theta3 > 0, -theta3 < 0) "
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
    job.fail_param("ik",
                   "expected \"closed-form\" or \"numerical\", "
                   "found \"" +
                       ik + "\"");
  }
  ffsm::ScalingFamily family;
  family.mass_law = *ffsm::parse_mass_law(study_mass_law(job));
  family.options = ffsm_path::scale_options(job);
  method = ffsm_path::ik_for_model(model, method);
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

Measurement grid(const Job& job, const ffsm::Model& model) {
  std::vector<std::string> laws;
  const ffsm::ScaleOptions options = ffsm_path::scale_options(job);
  auto measure = [&](const GridCombination& combination, const std::vector<double>& alphas) {
    ffsm::ScalingFamily family;
    family.mass_law = *ffsm::parse_mass_law(combination.law);
    family.options = options;
    family.options.base_mass = combination.base_mass;
    if (std::find(laws.begin(), laws.end(), combination.law) == laws.end()) {
      laws.push_back(combination.law);
    }
    const LegMeasurement leg =
        combination.leg == Leg::kFixedBend
            ? ffsm_path::fixed_bend(model, family, alphas, combination.standoff)
            : ffsm_path::fixed_standoff(model, family, alphas, combination.standoff,
                                        ffsm::IkMethod::kAuto);
    std::vector<GridPoint> points(alphas.size());
    for (std::size_t i = 0; i < alphas.size(); ++i) {
      if (!leg.ok[i]) continue;
      const ffsm::Model scaled = ffsm::scale(model, alphas[i], family.mass_law, family.options);
      ffsm::Data data;
      const ffsm::Conditioning c = ffsm::evaluate_conditioning(scaled, data, ffsm::Pose::identity(),
                                                               ffsm_path::joint_vector(leg.q[i]));
      points[i] = {true, c.sigma_min_J, c.sigma_min_gamma, c.norm_Jv_bar / c.norm_J,
                   c.sigma_min_J_star};
    }
    return points;
  };
  Measurement out = measure_grid(job, measure);
  std::vector<ffsm::MassLaw> parsed;
  for (const std::string& law : laws) parsed.push_back(*ffsm::parse_mass_law(law));
  const JointAngles reference = job.has("standoffs") ? job.standoff_list_param("standoffs")[0]
                                                     : job.standoff_param("standoff");
  out.checks.push_back(ffsm_path::fidelity_check(
      model, parsed, check_configurations(reference, job.seed()), job.model_path()));
  out.notes["computing_path"] =
      "src/ffsm: scale, fixed_bend/fixed_standoff legs (IK: closed form when the model is UR-DH "
      "form, else numerical), evaluate_conditioning (J, Jv_bar, Gamma, mass_matrix, "
      "generalized_jacobian J*; Jacobi SVD)";
  out.notes["ik"] = ffsm_path::ik_method_name(ffsm::IkMethod::kAuto);
  return out;
}

std::optional<std::array<double, 2>> reach_coefficients(const ffsm::Model& model) {
  try {
    const ffsm::DhTable dh = ffsm::dh_table_from_model(model);
    return std::array<double, 2>{dh.a[2] / dh.a[1], dh.d[4] / dh.a[1]};
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

double sigma_min_J(const ffsm::Model& model, const JointAngles& q) {
  ffsm::Data data;
  return ffsm::evaluate_conditioning(model, data, ffsm::Pose::identity(),
                                     ffsm_path::joint_vector(q))
      .sigma_min_J;
}

Measurement neutral_cause_ffsm(const Job& job, const ffsm::Model& model) {
  Measurement out = neutral_cause(
      job, [&](const JointAngles& q) { return sigma_min_J(model, q); }, reach_coefficients(model));
  out.notes["computing_path"] = "src/ffsm evaluate_conditioning on the job's model (Jacobi SVD)";
  return out;
}

Measurement elbow_constant(const Job& job, const ffsm::Model& model) {
  Measurement out = elbow(job, model);
  journal_determinant(
      job,
      [&](const JointAngles& q) {
        ffsm::Data data;
        return ffsm::evaluate_conditioning(model, data, ffsm::Pose::identity(),
                                           ffsm_path::joint_vector(q))
            .det_J.value_or(std::numeric_limits<double>::quiet_NaN());
      },
      out);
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
    case Study::kGrid:
      return grid(job, model);
    case Study::kNeutralCause:
      return neutral_cause_ffsm(job, model);
    case Study::kElbowConstant:
      return elbow_constant(job, model);
  }
  return {};
}

}  // namespace proofline::agents::study
