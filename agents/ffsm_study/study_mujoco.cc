// The MuJoCo engine of ffsm-study: every Jacobian from MuJoCo's routines on the
// job's model file or on this path's self-written scaled MJCF (agents/common/
// mujoco_*); its own fit, root finding and IK. Nothing from src/ffsm.

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "common/configurations.h"
#include "common/input_error.h"
#include "common/leg_measurement.h"
#include "common/mujoco_fidelity.h"
#include "common/mujoco_legs.h"
#include "ffsm_study/study.h"

namespace proofline::agents::study {
namespace {

using namespace mujoco_path;

constexpr double kDegree = M_PI / 180.0;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The job's model through MuJoCo: its description (for the writer) and the arm.
struct LiveModel {
  explicit LiveModel(const Job& job)
      : description(describe_arm(*compile_mjcf_file(job.model_path()), job.model_path())),
        arm(compile_mjcf_file(job.model_path()), job.model_path()) {}
  ArmDescription description;
  MujocoArm arm;
};

nlohmann::json writer_check(LiveModel& live, MujocoFamily& family, const JointAngles& reference,
                            const Job& job) {
  const std::vector<JointAngles> configurations = check_configurations(reference, job.seed());
  return fidelity_check(max_quantity_difference(family.at(1.0), live.arm, configurations),
                        static_cast<int>(configurations.size()), job.model_path());
}

MujocoFamily family_of(const LiveModel& live, const std::string& law) {
  ScaledArmOptions options;
  options.law = mass_law_exponents(law);
  return MujocoFamily(live.description, options);
}

Measurement neutral(const Job& job) {
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const std::vector<std::string> laws = job.string_list_param("mass_laws");
  for (std::size_t i = 0; i < laws.size(); ++i) {
    check_mass_law_name(laws[i], job.origin(), "$.params.mass_laws[" + std::to_string(i) + "]");
  }
  LiveModel live(job);
  Measurement out;
  const JointAngles zero{};
  for (const std::string& law : laws) {
    MujocoFamily family = family_of(live, law);
    std::vector<double> sigma_gamma, sigma_arm;
    for (double alpha : alphas) {
      const ArmQuantities q = family.at(alpha).evaluate(zero);
      sigma_gamma.push_back(q.sigma_min_gamma);
      sigma_arm.push_back(q.sigma_min_J);
    }
    out.metrics["neutral_sigma_gamma_" + law] = series("alpha", alphas, sigma_gamma);
    out.metrics["neutral_sigma_arm_" + law] = series("alpha", alphas, sigma_arm);
    if (out.checks.empty()) out.checks.push_back(writer_check(live, family, zero, job));
  }
  out.notes["computing_path"] =
      "MuJoCo Jacobians on the self-written scaled MJCF, Eigen JacobiSVD, q = 0";
  return out;
}

Measurement determinant(const Job& job) {
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const int samples = job.positive_int_param("samples", 200);
  LiveModel live(job);
  MujocoFamily family = family_of(live, study_mass_law(job));
  std::mt19937_64 generator(job.seed());
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  constexpr double kMinAbsS3S5 = 0.05;  // the quotient is 0/0 where s3·s5 vanishes

  std::vector<double> residual, error, constant, expected_constant, c23, s234;
  std::vector<int> used_counts;
  for (double alpha : alphas) {
    MujocoArm& arm = family.at(alpha);
    Eigen::MatrixXd features(samples, 3);
    Eigen::VectorXd quotient(samples);
    int used = 0;
    CameraPose camera;
    Matrix6 J;
    for (int s = 0; s < samples; ++s) {
      JointAngles q{};
      for (double& value : q) value = angle(generator);
      const double s3_s5 = std::sin(q[2]) * std::sin(q[4]);
      if (std::abs(s3_s5) < kMinAbsS3S5) continue;
      features.row(used) << std::cos(q[1]), std::cos(q[1] + q[2]), std::sin(q[1] + q[2] + q[3]);
      arm.camera_and_jacobian(q, camera, J);
      quotient[used] = J.determinant() / s3_s5;
      ++used;
    }
    used_counts.push_back(used);
    if (used < 3) {
      residual.push_back(kNan);
      error.push_back(kNan);
      constant.push_back(kNan);
      expected_constant.push_back(kNan);
      c23.push_back(kNan);
      s234.push_back(kNan);
      continue;
    }
    const Eigen::MatrixXd x = features.topRows(used);
    const Eigen::VectorXd y = quotient.head(used);
    const Eigen::Vector3d beta =
        Eigen::JacobiSVD<Eigen::MatrixXd>(x, Eigen::ComputeThinU | Eigen::ComputeThinV).solve(y);
    // The written model's signed DH lengths: rows 2 and 3 scaled by α, row 5 not.
    const double a2 = alpha * live.description.dh[1].a;
    const double a3 = alpha * live.description.dh[2].a;
    const double d5 = live.description.dh[4].d;
    residual.push_back((x * beta - y).norm() / y.norm());
    constant.push_back(beta[0]);
    expected_constant.push_back(a2 * a2 * a3);
    c23.push_back(beta[1] / beta[0]);
    s234.push_back(beta[2] / beta[0]);
    error.push_back(std::max(std::abs(c23.back() - a3 / a2), std::abs(s234.back() - d5 / a2)));
  }
  Measurement out;
  out.metrics["det_fit_residual"] = series("alpha", alphas, residual);
  out.metrics["coefficient_error"] = series("alpha", alphas, error);
  out.metrics["det_constant"] = series("alpha", alphas, constant);
  out.metrics["det_constant_expected"] = series("alpha", alphas, expected_constant);
  out.metrics["reach_c23"] = series("alpha", alphas, c23);
  out.metrics["reach_s234"] = series("alpha", alphas, s234);
  out.checks.push_back(writer_check(live, family, JointAngles{}, job));
  out.notes["computing_path"] =
      "det of MuJoCo's LOCAL camera Jacobian (mj_jacSite) on the self-written scaled MJCF, "
      "least squares by Eigen JacobiSVD";
  out.notes["samples_used"] = used_counts;
  out.notes["expected"] = "reach coefficients A3/A2 and D5/A2 with the signed DH lengths";
  return out;
}

// σ_min(J) − floor along θ3 (rad), the other joints at the posture.
double excess(MujocoArm& arm, JointAngles q, double theta3, double floor) {
  q[2] = theta3;
  return arm.evaluate(q).sigma_min_J - floor;
}

// The first θ3 from 0 in the direction of `direction` (±1) where σ_min(J) reaches
// the floor: bracketed by 0.25° steps, then bisection to 1e-12 rad; NaN within π never.
double floor_crossing(MujocoArm& arm, const JointAngles& posture, double floor, double direction) {
  if (excess(arm, posture, 0.0, floor) >= 0.0) return 0.0;
  const double step = 0.25 * kDegree * direction;
  double below = 0.0;
  for (int k = 1; std::abs(k * step) <= M_PI; ++k) {
    double above = k * step;
    if (excess(arm, posture, above, floor) < 0.0) {
      below = above;
      continue;
    }
    while (std::abs(above - below) > 1e-12) {
      const double middle = 0.5 * (above + below);
      (excess(arm, posture, middle, floor) >= 0.0 ? above : below) = middle;
    }
    return above;
  }
  return kNan;
}

Measurement elbow(const Job& job) {
  const ElbowGrid grid = elbow_grid(job);
  LiveModel live(job);
  std::vector<double> ratio, sigma;
  for (double degrees : grid.theta3_deg) {
    JointAngles q = grid.posture;
    q[2] = degrees * kDegree;
    const double s = live.arm.evaluate(q).sigma_min_J;
    const double abs_sin = std::abs(std::sin(q[2]));
    sigma.push_back(s);
    ratio.push_back(abs_sin > 1e-12 ? s / abs_sin : kNan);
  }
  const double positive = floor_crossing(live.arm, grid.posture, grid.floor, +1.0);
  const double negative = floor_crossing(live.arm, grid.posture, grid.floor, -1.0);
  Measurement out;
  out.metrics["elbow_ratio"] = series("theta3_deg", grid.theta3_deg, ratio);
  out.metrics["theta3_floor_deg"] = number_or_null(std::max(positive, -negative) / kDegree);
  out.metrics["theta3_floor_positive_deg"] = number_or_null(positive / kDegree);
  out.metrics["theta3_floor_negative_deg"] = number_or_null(negative / kDegree);
  out.metrics["elbow_sigma_arm"] = series("theta3_deg", grid.theta3_deg, sigma);
  out.notes["computing_path"] =
      "MuJoCo Jacobians (mj_jacSite) on the job's model, Eigen JacobiSVD; theta3_floor_deg = "
      "max(theta3 > 0, -theta3 < 0) where sigma_min(J) first reaches the floor outward from 0 "
      "(0.25 deg bracketing, bisection)";
  return out;
}

Measurement overfold(const Job& job) {
  const std::string ik = job.string_param("ik", "numerical");
  if (ik != "numerical") {
    throw InputError(job.origin() +
                     ": $.params.ik: expected \"numerical\" with engine "
                     "\"mujoco\" (its IK is its own damped least squares), found \"" +
                     ik + "\"");
  }
  const JointAngles q_ref = job.standoff_param("standoff");
  const std::vector<double> alphas = job.positive_list_param("alpha");
  LiveModel live(job);
  MujocoFamily family = family_of(live, study_mass_law(job));
  const CameraPose target = live.arm.evaluate(q_ref).camera;
  const LegMeasurement leg = fixed_standoff_leg(family, alphas, target, q_ref);
  Measurement out;
  add_leg_metrics(out.metrics, leg, "standoff_");
  out.checks.push_back(writer_check(live, family, q_ref, job));
  out.notes["computing_path"] =
      "MuJoCo Jacobians on the self-written scaled MJCF, own damped least squares IK with "
      "branch continuation";
  out.notes["fixed_standoff"] = leg_notes(leg);
  if (!leg.all_ok()) out.notes["warning"] = "IK failed at some alpha: those points are null";
  return out;
}

}  // namespace

Measurement measure_mujoco(const Job& job, Study study) {
  switch (study) {
    case Study::kNeutral:
      return neutral(job);
    case Study::kDeterminant:
      return determinant(job);
    case Study::kElbow:
      return elbow(job);
    case Study::kOverfold:
      return overfold(job);
  }
  return {};
}

}  // namespace proofline::agents::study
