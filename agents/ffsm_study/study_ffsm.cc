// The ffsm engine of ffsm-study: src/ffsm's studies.h, σ_min by Jacobi SVD.

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "agents/common/computing_path.h"
#include "agents/common/configurations.h"
#include "agents/common/ffsm_path.h"
#include "agents/common/leg_measurement.h"
#include "agents/ffsm_study/grid.h"
#include "agents/ffsm_study/journal_studies.h"
#include "agents/ffsm_study/study.h"
#include "src/common/angles.h"
#include "src/common/error.h"
#include "src/ffsm/conditioning.h"
#include "src/ffsm/studies.h"
#include "src/ffsm/ur_dh.h"
#include "src/ffsm/ur_ik.h"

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

Measurement determinant(const Job& job, const ffsm::Model& model) {
  ffsm::DeterminantParameters parameters;
  parameters.alphas = job.positive_list_param("alpha");
  parameters.samples = job.positive_int_param("samples", 200);
  parameters.seed = job.seed();
  parameters.family.mass_law = *ffsm::parse_mass_law(study_mass_law(job));
  parameters.family.options = ffsm_path::scale_options(job);
  // det J = c·(c2 + (A3/A2)·c23 + (D5/A2)·s234)·s3·s5 is a statement about the UR
  // family, read in that family's joints 2 to 5: any other arm is refused, not fitted.
  const ffsm::UrGeometryRecovery ur = ffsm::ur_geometry_from_model(model);
  if (!ur.ok) {
    throw InputError(job.model_path() + ": " + kUrOnly + ", found " + ur.reason);
  }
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
  out.checks.push_back(ffsm_path::fidelity_check(
      model, {parameters.family.mass_law},
      check_configurations(JointAngles(model.joints(), 0.0), job.seed()), job.model_path()));
  out.notes["computing_path"] =
      "src/ffsm determinant_factors (det of the LOCAL camera Jacobian, column-pivoted QR fit)";
  out.notes["samples_used"] = fit.samples_used;
  out.notes["expected"] = "reach coefficients A3/A2 and D5/A2 with the signed DH lengths";
  return out;
}

constexpr double kFloorToleranceDeg = 1e-9;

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
  // studies.h bisects each crossing to 1e-12 rad (5.7e-11 deg); 1e-9 deg is stated.
  out.metrics["theta3_floor_deg"] =
      scalar_with_tolerance(sweep.abs_theta3_floor / kDegree, kFloorToleranceDeg);
  out.metrics["theta3_floor_positive_deg"] =
      scalar_with_tolerance(sweep.theta3_floor_positive / kDegree, kFloorToleranceDeg);
  out.metrics["theta3_floor_negative_deg"] =
      scalar_with_tolerance(sweep.theta3_floor_negative / kDegree, kFloorToleranceDeg);
  out.metrics["elbow_sigma_arm"] = series("theta3_deg", grid.theta3_deg, sweep.sigma_min_J);
  // The elbow study reads the job's model unscaled: its check is that src/ffsm's model
  // of the file gives the quantities MuJoCo gives for it (the α = 1 check, any law).
  out.checks.push_back(ffsm_path::fidelity_check(model, {ffsm::MassLaw::kLinear},
                                                 check_configurations(grid.posture, job.seed()),
                                                 job.model_path()));
  out.notes["computing_path"] =
      "src/ffsm elbow_study on the job's model; theta3_floor_deg = max(theta3 > 0, -theta3 < 0) "
      "where sigma_min(J) first reaches the floor outward from 0 (bisection on sigma_min)";
  return out;
}

// The α of the largest |sin θ3| on the fixed-standoff leg, refined from the claim's grid
// (the grid is the starting point, not the answer): golden-section search on |sin θ3|(α)
// in [α_{k−1}, α_{k+1}] around the grid argmax k until the bracket is narrower than
// kPeakTolerance; each evaluation continues the IK branch along the grid points up to
// α_{k−1} and then to α, so it stays on the branch the grid followed. A grid argmax at
// an end of the grid is that end (the largest value on the closed range lies there).
struct Peak {
  double alpha = 0.0;
  double abs_sin_theta3 = 0.0;
  double bracket = 0.0;  ///< width of the final bracket (0 at an end of the grid)
  int evaluations = 0;
  bool interior = false;
};

constexpr double kPeakTolerance = 1e-7;
// The tolerance reported with standoff_peak_alpha: ten times the final bracket, because
// near a smooth maximum |sin θ3| differs from its peak by ~(α − α*)², so comparisons of
// two values within ~1e-8 of α* are decided by rounding.
constexpr double kPeakReportedTolerance = 1e-6;

Peak refine_peak(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                 const std::vector<double>& alphas, const JointAngles& q_ref, ffsm::IkMethod method,
                 int elbow, const LegMeasurement& leg) {
  std::size_t k = alphas.size();
  for (std::size_t i = 0; i < alphas.size(); ++i) {
    if (std::isfinite(leg.abs_sin_theta3[i]) &&
        (k == alphas.size() || leg.abs_sin_theta3[i] > leg.abs_sin_theta3[k])) {
      k = i;
    }
  }
  Peak peak;
  if (k == alphas.size()) {
    peak.alpha = peak.abs_sin_theta3 = std::numeric_limits<double>::quiet_NaN();
    return peak;
  }
  peak.alpha = alphas[k];
  peak.abs_sin_theta3 = leg.abs_sin_theta3[k];
  if (k == 0 || k + 1 == alphas.size() || !std::is_sorted(alphas.begin(), alphas.end())) {
    return peak;
  }
  const std::vector<double> prefix(alphas.begin(), alphas.begin() + static_cast<long>(k));
  auto value = [&](double alpha) {
    std::vector<double> path = prefix;
    path.push_back(alpha);
    ++peak.evaluations;
    const LegMeasurement walk =
        ffsm_path::fixed_standoff(model, family, path, q_ref, method, elbow);
    return walk.ok.back() ? walk.abs_sin_theta3.back() : -1.0;
  };
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = alphas[k - 1], b = alphas[k + 1];
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = value(c), fd = value(d);
  while (b - a > kPeakTolerance) {
    if (fc >= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - ratio * (b - a);
      fc = value(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + ratio * (b - a);
      fd = value(d);
    }
  }
  const double best = fc >= fd ? c : d;
  const double best_value = std::max(fc, fd);
  if (best_value >= peak.abs_sin_theta3) {
    peak.alpha = best;
    peak.abs_sin_theta3 = best_value;
  }
  peak.bracket = b - a;
  peak.interior = true;
  return peak;
}

// σ_min(J) and σ_min(Γ) beyond the peak: at α* and at every grid α > α*, the IK branch
// continued along the grid up to α_{k−1}, then α*, then the grid beyond it. Null series
// when the peak is not interior (there is no "beyond the peak" on the grid's range).
void add_beyond_peak(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                     const std::vector<double>& alphas, const JointAngles& q_ref,
                     ffsm::IkMethod method, int elbow, const Peak& peak, nlohmann::json& metrics) {
  if (!peak.interior) {
    metrics["beyond_peak_sigma_arm"] = nullptr;
    metrics["beyond_peak_sigma_gamma"] = nullptr;
    return;
  }
  std::vector<double> path;
  for (double alpha : alphas) {
    if (alpha < peak.alpha) path.push_back(alpha);
  }
  const std::size_t first = path.size();
  path.push_back(peak.alpha);
  for (double alpha : alphas) {
    if (alpha > peak.alpha) path.push_back(alpha);
  }
  const LegMeasurement walk = ffsm_path::fixed_standoff(model, family, path, q_ref, method, elbow);
  const std::vector<double> x(walk.alpha.begin() + static_cast<long>(first), walk.alpha.end());
  const std::vector<double> arm(walk.sigma_arm.begin() + static_cast<long>(first),
                                walk.sigma_arm.end());
  const std::vector<double> gamma(walk.sigma_gamma.begin() + static_cast<long>(first),
                                  walk.sigma_gamma.end());
  metrics["beyond_peak_sigma_arm"] = series("alpha", x, arm);
  metrics["beyond_peak_sigma_gamma"] = series("alpha", x, gamma);
}

// One standoff of the overfold study: the leg's series, the refined peak, beyond it.
struct OverfoldAt {
  nlohmann::json metrics = nlohmann::json::object();
  nlohmann::json peak_notes;
  LegMeasurement leg;
};

OverfoldAt overfold_at(const ffsm::Model& model, const ffsm::ScalingFamily& family,
                       const std::vector<double>& alphas, const JointAngles& q_ref,
                       ffsm::IkMethod method, int elbow) {
  OverfoldAt out;
  out.leg = ffsm_path::fixed_standoff(model, family, alphas, q_ref, method, elbow);
  add_leg_metrics(out.metrics, out.leg, "standoff_");
  const Peak peak = refine_peak(model, family, alphas, q_ref, method, elbow, out.leg);
  out.metrics["standoff_peak_alpha"] =
      peak.interior ? scalar_with_tolerance(peak.alpha, kPeakReportedTolerance)
                    : number_or_null(peak.alpha);
  out.metrics["standoff_peak_sin_theta3"] = number_or_null(peak.abs_sin_theta3);
  add_beyond_peak(model, family, alphas, q_ref, method, elbow, peak, out.metrics);
  out.peak_notes = {
      {"method", peak.interior ? "golden-section search on |sin theta3|(alpha) in the grid "
                                 "bracket around the grid argmax, IK continued along the grid"
                               : "the grid argmax is an end of the grid: reported as is"},
      {"tolerance_alpha", kPeakTolerance},
      {"final_bracket", peak.bracket},
      {"evaluations", peak.evaluations}};
  return out;
}

// params.standoff, or with params.standoffs (a skeptic) one variant per standoff.
Measurement overfold(const Job& job, const ffsm::Model& model) {
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const int elbow = ffsm_path::leg_elbow_joint(job, model);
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
  Measurement out;
  bool all_ok = true;
  JointAngles reference{};
  if (job.has("standoffs")) {
    const std::vector<JointAngles> standoffs = job.standoff_list_param("standoffs");
    reference = standoffs[0];
    nlohmann::json peaks = nlohmann::json::array();
    for (std::size_t s = 0; s < standoffs.size(); ++s) {
      const JointAngles& q = standoffs[s];
      const OverfoldAt at = overfold_at(model, family, alphas, q, method, elbow);
      all_ok = all_ok && at.leg.all_ok();
      const std::string label =
          "standoff " + std::to_string(s + 1) + " (q_ref " + angles_text(q, " ") + ")";
      out.variants.push_back(
          {{"label", label}, {"params", {{"standoff", {{"q_ref", q}}}}}, {"metrics", at.metrics}});
      nlohmann::json detail = at.peak_notes;
      detail["label"] = label;
      peaks.push_back(detail);
    }
    out.notes["peak"] = peaks;
  } else {
    reference = job.standoff_param("standoff");
    const OverfoldAt at = overfold_at(model, family, alphas, reference, method, elbow);
    all_ok = at.leg.all_ok();
    out.metrics = at.metrics;
    out.notes["peak"] = at.peak_notes;
    out.notes["fixed_standoff"] = leg_notes(at.leg);
  }
  out.checks.push_back(ffsm_path::fidelity_check(
      model, {family.mass_law}, check_configurations(reference, job.seed()), job.model_path()));
  out.notes["computing_path"] = "src/ffsm fixed_standoff_leg";
  out.notes["ik"] = ffsm_path::ik_method_name(method);
  if (!all_ok) out.notes["warning"] = "IK failed at some alpha: those points are null";
  return out;
}

Measurement grid(const Job& job, const ffsm::Model& model) {
  std::vector<std::string> laws;
  const int elbow = ffsm_path::leg_elbow_joint(job, model);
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
            ? ffsm_path::fixed_bend(model, family, alphas, combination.standoff, elbow)
            : ffsm_path::fixed_standoff(model, family, alphas, combination.standoff,
                                        ffsm::IkMethod::kAuto, elbow);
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
      job, model.joints(), [&](const JointAngles& q) { return sigma_min_J(model, q); },
      reach_coefficients(model));
  out.checks.push_back(ffsm_path::fidelity_check(
      model, {ffsm::MassLaw::kLinear},
      check_configurations(JointAngles(model.joints(), 0.0), job.seed()), job.model_path()));
  out.notes["computing_path"] = "src/ffsm evaluate_conditioning on the job's model (Jacobi SVD)";
  return out;
}

Measurement elbow_constant(const Job& job, const ffsm::Model& model) {
  Measurement out = elbow(job, model);
  journal_determinant(
      job, model.joints(),
      [&](const JointAngles& q) {
        ffsm::Data data;
        return ffsm::evaluate_conditioning(model, data, ffsm::Pose::identity(),
                                           ffsm_path::joint_vector(q))
            .det_J.value_or(std::numeric_limits<double>::quiet_NaN());
      },
      out);
  return out;
}

// What each study of this engine computes with (agents/PROTOCOL.md §4).
ComputingPath computing_path(const Job& job, Study study) {
  const std::string self = "agents/ffsm_study/study_ffsm.cc";
  using ffsm::IkMethod;
  switch (study) {
    case Study::kNeutral:
      return computing_path_of(job, "src/ffsm", "params.alpha x params.mass_laws at q = 0",
                               "none: one value per alpha and law",
                               ffsm_path::computing_sources(IkMethod::kClosedForm, {self}));
    case Study::kDeterminant:
      return computing_path_of(
          job, "src/ffsm",
          "params.samples configurations uniform in (-pi, pi]^6 per alpha (mt19937_64, seed " +
              std::to_string(job.seed()) + "), |s3 s5| >= 0.05",
          "least squares of det J/(s3 s5) on (c2, c23, s234), column-pivoted QR "
          "(src/ffsm determinant_factors)",
          ffsm_path::computing_sources(IkMethod::kClosedForm, {self, "src/ffsm/ur_dh.cc"}),
          "linear (lengths alone decide det J)");
    case Study::kElbow:
    case Study::kElbowConstant: {
      ComputingPath path = computing_path_of(
          job, "src/ffsm",
          "theta3 grid of params (deg), other joints at params.posture; floor crossings by "
          "bracketing and bisection to 1e-12 rad on sigma_min(J) (src/ffsm elbow_study)",
          study == Study::kElbow ? "none; floor = max over both sides"
                                 : "none; floor = max over both sides; determinant in the "
                                   "journal's angles by least squares (journal_studies.cc)",
          ffsm_path::computing_sources(
              IkMethod::kClosedForm,
              study == Study::kElbow
                  ? std::vector<std::string>{self}
                  : std::vector<std::string>{self, "agents/ffsm_study/journal_studies.cc"}),
          "not used (the job's model, alpha = 1)");
      path.standoff = "params.posture";
      return path;
    }
    case Study::kOverfold: {
      ComputingPath path = computing_path_of(
          job, "src/ffsm",
          "params.alpha grid; the peak refined from the grid argmax by golden-section search "
          "to a bracket of 1e-7 (reported tolerance 1e-6)",
          "none: one value per alpha; beyond the peak: alpha* and the grid beyond it",
          ffsm_path::computing_sources(job.string_param("ik", "closed-form") == "numerical"
                                           ? IkMethod::kNumerical
                                           : IkMethod::kClosedForm,
                                       {self}));
      path.other = {{"ik", job.string_param("ik", "closed-form")}};
      return path;
    }
    case Study::kGrid:
      return computing_path_of(
          job, "src/ffsm",
          "params.alpha over mass laws x base masses x standoffs x legs (agents/ffsm_study/"
          "grid.cc)",
          "min and max over the grid per alpha (grid.cc); star_net_gain the minimum ratio",
          ffsm_path::computing_sources(IkMethod::kAuto, {self, "agents/ffsm_study/grid.cc"}),
          "linear");
    case Study::kNeutralCause:
      return computing_path_of(
          job, "src/ffsm",
          "random configurations of each zero family and off it, random walks from q = 0 "
          "(mt19937_64, seed " +
              std::to_string(job.seed()) + ")",
          "max, min, medians and rank correlations (agents/ffsm_study/journal_studies.cc)",
          ffsm_path::computing_sources(IkMethod::kClosedForm,
                                       {self, "agents/ffsm_study/journal_studies.cc"}),
          "not used (the job's model, alpha = 1)");
  }
  return {};
}

Measurement measure_study(const Job& job, Study study, const ffsm::Model& model) {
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

}  // namespace

Measurement measure_ffsm(const Job& job, Study study) {
  const ffsm::Model model = ffsm_path::load_job_model(job);
  Measurement out = measure_study(job, study, model);
  out.computing_path = computing_path(job, study);
  return out;
}

}  // namespace proofline::agents::study
