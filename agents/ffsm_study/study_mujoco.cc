// The MuJoCo engine of ffsm-study: every Jacobian from MuJoCo's routines on the
// job's model file or on this path's self-written scaled MJCF (agents/common/
// mujoco_*); its own fit, root finding and IK. Nothing from src/ffsm.

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>

#include "agents/common/computing_path.h"
#include "agents/common/configurations.h"
#include "agents/common/leg_measurement.h"
#include "agents/common/mujoco_fidelity.h"
#include "agents/common/mujoco_free_floating.h"
#include "agents/common/mujoco_legs.h"
#include "agents/common/mujoco_scaled_model.h"
#include "agents/common/mujoco_sources.h"
#include "agents/ffsm_study/grid.h"
#include "agents/ffsm_study/journal_studies.h"
#include "agents/ffsm_study/study.h"
#include "src/common/angles.h"
#include "src/common/error.h"

namespace proofline::agents::study {
namespace {

using namespace mujoco_path;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The job's model through MuJoCo: the arm (with the job's frame) and, for a DH-form
// model, its description (the DH writer's input and the determinant's expected values).
struct LiveModel {
  // Not in DH form: no description, the in-place scaling, no DH table.
  explicit LiveModel(const Job& job)
      : arm(live_arm(job)), description(describe_arm(arm.model(), job.model_path())) {}
  MujocoArm arm;
  std::optional<ArmDescription> description;
};

nlohmann::json writer_check(LiveModel& live, MujocoFamily& family, const JointAngles& reference,
                            const Job& job) {
  const std::vector<JointAngles> configurations = check_configurations(reference, job.seed());
  return fidelity_check(max_quantity_difference(family.at(1.0), live.arm, configurations),
                        static_cast<int>(configurations.size()), job.model_path());
}

MujocoFamily family_of(const Job& job, const LiveModel& live, const std::string& law) {
  ScaledArmOptions options;
  options.law = mass_law_exponents(law);
  return family_for_job(job, live.arm, options);
}

Measurement neutral(const Job& job) {
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const std::vector<std::string> laws = job.string_list_param("mass_laws");
  for (std::size_t i = 0; i < laws.size(); ++i) {
    check_mass_law_name(laws[i], job.origin(), job.param_path("mass_laws").index(i));
  }
  LiveModel live(job);
  Measurement out;
  const JointAngles zero(live.arm.joints(), 0.0);
  for (const std::string& law : laws) {
    MujocoFamily family = family_of(job, live, law);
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

// The UR family as the DH table read from MuJoCo's model shows it: six rows with the
// twists (π/2, 0, 0, π/2, −π/2, 0) and a1 = a4 = a5 = a6 = 0 (1e-9).
void require_ur_family(const LiveModel& live, const Job& job) {
  if (!live.description) {
    throw InputError(job.model_path() + ": " + kUrOnly +
                     ", found a model that is not in DH form (no DH table)");
  }
  constexpr double kTolerance = 1e-9;
  const double twist[6] = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};
  const bool zero_a[6] = {true, false, false, true, true, true};
  for (int i = 0; i < 6; ++i) {
    const DhRow& row = live.description->dh[i];
    const double dt = std::abs(std::remainder(row.alpha - twist[i], 2.0 * kPi));
    if (dt > kTolerance || (zero_a[i] && std::abs(row.a) > kTolerance)) {
      throw InputError(job.model_path() + ": " + kUrOnly + ", found DH row " +
                       std::to_string(i + 1) + " with alpha " + short_number(row.alpha) +
                       " rad and a " + short_number(row.a) + " m");
    }
  }
}

Measurement determinant(const Job& job) {
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const int samples = job.positive_int_param("samples", 200);
  LiveModel live(job);
  require_ur_family(live, job);
  MujocoFamily family = family_of(job, live, study_mass_law(job));
  std::mt19937_64 generator(job.seed());
  std::uniform_real_distribution<double> angle(-kPi, kPi);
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
      JointAngles q(6);  // det J: six-joint arms only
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
    // The written model's signed DH lengths: rows 2 and 3 scaled by α, row 5 not. A model
    // not in DH form has no such lengths: its expected values are null.
    const double a2 = live.description ? alpha * live.description->dh[1].a : kNan;
    const double a3 = live.description ? alpha * live.description->dh[2].a : kNan;
    const double d5 = live.description ? live.description->dh[4].d : kNan;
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
  out.checks.push_back(writer_check(live, family, JointAngles(live.arm.joints(), 0.0), job));
  out.notes["computing_path"] =
      "det of MuJoCo's LOCAL camera Jacobian (mj_jacSite) on the self-written scaled MJCF, "
      "least squares by Eigen JacobiSVD";
  out.notes["samples_used"] = used_counts;
  out.notes["expected"] = "reach coefficients A3/A2 and D5/A2 with the signed DH lengths";
  return out;
}

// The studies on the job's model itself (elbow, neutral-cause, elbow-constant) scale
// nothing, so their check is of the Jacobian they read: MuJoCo's LOCAL camera J against
// central differences of the camera pose MuJoCo computes (step 1e-6 rad; linear rows
// R_eᵀ Δp/2h, angular rows the skew part of R_eᵀ ΔR/2h), at the check configurations.
constexpr double kJacobianTolerance = 1e-6;

nlohmann::json jacobian_check(MujocoArm& arm, const JointAngles& reference, const Job& job) {
  constexpr double h = 1e-6;
  double worst = 0.0;
  const std::vector<JointAngles> configurations = check_configurations(reference, job.seed());
  for (const JointAngles& q : configurations) {
    CameraPose at, plus, minus;
    Matrix6 J, unused;
    arm.camera_and_jacobian(q, at, J);
    for (int i = 0; i < 6; ++i) {
      JointAngles qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      arm.camera_and_jacobian(qp, plus, unused);
      arm.camera_and_jacobian(qm, minus, unused);
      const Eigen::Vector3d v =
          at.rotation.transpose() * (plus.position - minus.position) / (2 * h);
      const Eigen::Matrix3d s =
          at.rotation.transpose() * (plus.rotation - minus.rotation) / (2 * h);
      const Eigen::Vector3d w(s(2, 1) - s(1, 2), s(0, 2) - s(2, 0), s(1, 0) - s(0, 1));
      worst = std::max({worst, (J.col(i).head<3>() - v).cwiseAbs().maxCoeff(),
                        (J.col(i).tail<3>() - 0.5 * w).cwiseAbs().maxCoeff()});
    }
  }
  return check("MuJoCo's camera Jacobian equals central differences of MuJoCo's camera pose",
               worst <= kJacobianTolerance,
               "max |J - J_fd| " + short_number(worst) + " over " +
                   std::to_string(configurations.size()) + " configurations (tolerance " +
                   short_number(kJacobianTolerance) + ")");
}

// σ_min(J) − floor along θ3 (rad), the other joints at the posture.
double excess(MujocoArm& arm, JointAngles q, int elbow, double theta3, double floor) {
  q[elbow] = theta3;
  return arm.evaluate(q).sigma_min_J - floor;
}

// The first θ3 from 0 in the direction of `direction` (±1) where σ_min(J) reaches
// the floor: bracketed by 0.25° steps, then the Illinois method (regula falsi with the
// retained end's value halved, Dowell & Jarratt 1971) to a bracket of 1e-12 rad — a
// root finder of its own, not src/ffsm's bisection; NaN when π is reached first.
double floor_crossing(MujocoArm& arm, const JointAngles& posture, int elbow, double floor,
                      double direction) {
  if (excess(arm, posture, elbow, 0.0, floor) >= 0.0) return 0.0;
  const double step = 0.25 * kDegree * direction;
  double below = 0.0;
  for (int k = 1; std::abs(k * step) <= kPi; ++k) {
    double above = k * step;
    if (excess(arm, posture, elbow, above, floor) < 0.0) {
      below = above;
      continue;
    }
    double f_below = excess(arm, posture, elbow, below, floor);
    double f_above = excess(arm, posture, elbow, above, floor);
    int retained = 0;  // +1: `above` was kept last time, −1: `below`
    for (int iteration = 0; std::abs(above - below) > 1e-12 && iteration < 200; ++iteration) {
      double x = (below * f_above - above * f_below) / (f_above - f_below);
      // A bracket shrinking on one side only falls back to its midpoint.
      if (!(x > std::min(below, above) && x < std::max(below, above)) || iteration % 20 == 19) {
        x = 0.5 * (below + above);
      }
      const double f = excess(arm, posture, elbow, x, floor);
      if (f >= 0.0) {
        above = x;
        f_above = f;
        if (retained == -1) f_below *= 0.5;
        retained = -1;
      } else {
        below = x;
        f_below = f;
        if (retained == 1) f_above *= 0.5;
        retained = 1;
      }
    }
    return above;
  }
  return kNan;
}

Measurement elbow(const Job& job) {
  const ElbowGrid grid = elbow_grid(job);
  LiveModel live(job);
  std::vector<std::string> joint_names;
  for (int i = 0; i < live.arm.joints(); ++i) joint_names.push_back(live.arm.joint_name(i));
  const int elbow_joint = elbow_joint_index(job, joint_names);
  std::vector<double> ratio, sigma;
  for (double degrees : grid.theta3_deg) {
    JointAngles q = grid.posture;
    q[elbow_joint] = degrees * kDegree;
    const double s = live.arm.evaluate(q).sigma_min_J;
    const double abs_sin = std::abs(std::sin(q[elbow_joint]));
    sigma.push_back(s);
    ratio.push_back(abs_sin > 1e-12 ? s / abs_sin : kNan);
  }
  const double positive = floor_crossing(live.arm, grid.posture, elbow_joint, grid.floor, +1.0);
  const double negative = floor_crossing(live.arm, grid.posture, elbow_joint, grid.floor, -1.0);
  Measurement out;
  out.metrics["elbow_ratio"] = series("theta3_deg", grid.theta3_deg, ratio);
  // Each crossing bisected to 1e-12 rad (5.7e-11 deg); 1e-9 deg is stated.
  constexpr double kFloorToleranceDeg = 1e-9;
  out.metrics["theta3_floor_deg"] =
      scalar_with_tolerance(std::max(positive, -negative) / kDegree, kFloorToleranceDeg);
  out.metrics["theta3_floor_positive_deg"] =
      scalar_with_tolerance(positive / kDegree, kFloorToleranceDeg);
  out.metrics["theta3_floor_negative_deg"] =
      scalar_with_tolerance(negative / kDegree, kFloorToleranceDeg);
  out.metrics["elbow_sigma_arm"] = series("theta3_deg", grid.theta3_deg, sigma);
  out.checks.push_back(jacobian_check(live.arm, grid.posture, job));
  out.notes["computing_path"] =
      "MuJoCo Jacobians (mj_jacSite) on the job's model, Eigen JacobiSVD; theta3_floor_deg = "
      "max(theta3 > 0, -theta3 < 0) where sigma_min(J) first reaches the floor outward from 0 "
      "(0.25 deg bracketing, bisection)";
  return out;
}

// The α of the largest |sin θ3| on the fixed-standoff leg, found without the claim's
// grid: continuation along the IK branch from α = 1 to the grid's last α in steps of
// kWalkStep (each solve seeded with the previous solution), then, around the walk's
// argmax, bisection on the sign of the slope of |sin θ3|(α) (central difference of
// ±kSlopeStep, both solves seeded from the walk) until the bracket is narrower than
// kPeakTolerance. An argmax at an end of the walk is that end.
struct Peak {
  double alpha = kNan;
  double abs_sin_theta3 = kNan;
  double bracket = 0.0;
  int solves = 0;
  bool interior = false;
  JointAngles q{};  ///< the IK solution at alpha
};

constexpr double kWalkStep = 0.01;
constexpr double kSlopeStep = 1e-5;
constexpr double kPeakTolerance = 1e-7;
// Reported with standoff_peak_alpha: ten times the final bracket (the slope's sign is
// decided by rounding within ~1e-10 of α*, and the two IK solves by 1e-12 each).
constexpr double kPeakReportedTolerance = 1e-6;

Peak continuation_peak(MujocoFamily& family, const CameraPose& target, const JointAngles& q_ref,
                       double alpha_end) {
  Peak peak;
  const int elbow = family.elbow_joint();
  MujocoArm& unscaled = family.at(1.0);
  DlsResult solved = solve_camera_pose(unscaled, target, q_ref);
  ++peak.solves;
  std::vector<double> walk_alpha{1.0}, walk_value;
  std::vector<JointAngles> walk_q{solved.q};
  walk_value.push_back(solved.converged ? std::abs(std::sin(solved.q[elbow])) : kNan);
  const int steps = std::max(1, static_cast<int>(std::ceil((alpha_end - 1.0) / kWalkStep)));
  for (int i = 1; i <= steps && solved.converged; ++i) {
    const double alpha = 1.0 + (alpha_end - 1.0) * i / steps;
    solved = solve_camera_pose(family.at(alpha), target, walk_q.back());
    ++peak.solves;
    walk_alpha.push_back(alpha);
    walk_q.push_back(solved.q);
    walk_value.push_back(solved.converged ? std::abs(std::sin(solved.q[elbow])) : kNan);
  }
  std::size_t k = walk_value.size();
  for (std::size_t i = 0; i < walk_value.size(); ++i) {
    if (std::isfinite(walk_value[i]) && (k == walk_value.size() || walk_value[i] > walk_value[k])) {
      k = i;
    }
  }
  if (k == walk_value.size()) return peak;
  peak.alpha = walk_alpha[k];
  peak.abs_sin_theta3 = walk_value[k];
  if (k == 0 || k + 1 == walk_value.size() || !std::isfinite(walk_value[k + 1])) return peak;
  // The solve at α seeded from the walk's point before the bracket (a step of ≤ 0.02).
  const JointAngles seed = walk_q[k - 1];
  JointAngles last_q{};
  auto abs_sin_at = [&](double alpha, bool& ok) {
    MujocoArm& arm = family.at(alpha);
    const DlsResult result = solve_camera_pose(arm, target, seed);
    ++peak.solves;
    ok = ok && result.converged;
    last_q = result.q;
    return std::abs(std::sin(result.q[elbow]));
  };
  double low = walk_alpha[k - 1], high = walk_alpha[k + 1];
  bool ok = true;
  while (high - low > kPeakTolerance && ok) {
    const double middle = 0.5 * (low + high);
    const double slope = abs_sin_at(middle + kSlopeStep, ok) - abs_sin_at(middle - kSlopeStep, ok);
    (slope > 0.0 ? low : high) = middle;
  }
  if (!ok) return peak;  // an IK failure inside the bracket: the walk's argmax stands
  const double alpha = 0.5 * (low + high);
  bool value_ok = true;
  const double value = abs_sin_at(alpha, value_ok);
  if (value_ok) {
    peak.alpha = alpha;
    peak.abs_sin_theta3 = value;
    peak.q = last_q;
    peak.bracket = high - low;
    peak.interior = true;
  }
  return peak;
}

// σ_min(J) and σ_min(Γ) at α* and at every grid α > α*, continuing the IK branch from
// the peak's solution in steps of at most kWalkStep. Null series when the peak is not
// interior; null points where the IK failed.
void add_beyond_peak(MujocoFamily& family, const CameraPose& target,
                     const std::vector<double>& alphas, const Peak& peak, nlohmann::json& metrics) {
  if (!peak.interior) {
    metrics["beyond_peak_sigma_arm"] = nullptr;
    metrics["beyond_peak_sigma_gamma"] = nullptr;
    return;
  }
  std::vector<double> x{peak.alpha}, arm_sigma, gamma_sigma;
  const ArmQuantities at_peak = family.at(peak.alpha).evaluate(peak.q);
  arm_sigma.push_back(at_peak.sigma_min_J);
  gamma_sigma.push_back(at_peak.sigma_min_gamma);
  std::vector<double> goals;
  for (double alpha : alphas) {
    if (alpha > peak.alpha) goals.push_back(alpha);
  }
  std::sort(goals.begin(), goals.end());
  double current = peak.alpha;
  JointAngles seed = peak.q;
  bool ok = true;
  for (double goal : goals) {
    const int steps = std::max(1, static_cast<int>(std::ceil((goal - current) / kWalkStep)));
    DlsResult result;
    for (int k = 1; k <= steps; ++k) {
      const double alpha = k == steps ? goal : current + (goal - current) * k / steps;
      result = solve_camera_pose(family.at(alpha), target, seed);
      seed = result.q;
      ok = ok && result.converged;
    }
    const ArmQuantities q = family.at(goal).evaluate(result.q);
    x.push_back(goal);
    arm_sigma.push_back(ok ? q.sigma_min_J : kNan);
    gamma_sigma.push_back(ok ? q.sigma_min_gamma : kNan);
    current = goal;
  }
  metrics["beyond_peak_sigma_arm"] = series("alpha", x, arm_sigma);
  metrics["beyond_peak_sigma_gamma"] = series("alpha", x, gamma_sigma);
}

Measurement overfold(const Job& job) {
  const std::string ik = job.string_param("ik", "numerical");
  if (ik != "numerical") {
    job.fail_param("ik",
                   "expected \"numerical\" with engine "
                   "\"mujoco\" (its IK is its own damped least squares), found \"" +
                       ik + "\"");
  }
  if (job.has("standoffs")) {
    job.fail_param("standoffs",
                   "expected no list of standoffs with engine \"mujoco\" (the overfold study's "
                   "variants per standoff run on engine \"ffsm\"), found one");
  }
  const JointAngles q_ref = job.standoff_param("standoff");
  const std::vector<double> alphas = job.positive_list_param("alpha");
  LiveModel live(job);
  MujocoFamily family = family_of(job, live, study_mass_law(job));
  const CameraPose target = live.arm.evaluate(q_ref).camera;
  const LegMeasurement leg = fixed_standoff_leg(family, alphas, target, q_ref);
  Measurement out;
  add_leg_metrics(out.metrics, leg, "standoff_");
  const Peak peak =
      continuation_peak(family, target, q_ref, *std::max_element(alphas.begin(), alphas.end()));
  out.metrics["standoff_peak_alpha"] =
      peak.interior ? scalar_with_tolerance(peak.alpha, kPeakReportedTolerance)
                    : number_or_null(peak.alpha);
  out.metrics["standoff_peak_sin_theta3"] = number_or_null(peak.abs_sin_theta3);
  add_beyond_peak(family, target, alphas, peak, out.metrics);
  out.checks.push_back(writer_check(live, family, q_ref, job));
  out.notes["computing_path"] =
      "MuJoCo Jacobians on the self-written scaled MJCF, own damped least squares IK with "
      "branch continuation";
  out.notes["peak"] = {
      {"method", peak.interior ? "continuation along the IK branch from alpha = 1 (step 0.01, "
                                 "independent of the claim's grid), then bisection on the sign "
                                 "of the central-difference slope of |sin theta3|(alpha)"
                               : "the continuation's argmax is an end of its walk: reported as is"},
      {"tolerance_alpha", kPeakTolerance},
      {"final_bracket", peak.bracket},
      {"ik_solves", peak.solves}};
  out.notes["fixed_standoff"] = leg_notes(leg);
  if (!leg.all_ok()) out.notes["warning"] = "IK failed at some alpha: those points are null";
  return out;
}

// Relative agreement of the simulated twist with J*·q̇ that passes the check; RK4 at
// 1e-4 s over 0.01 s leaves momentum drift many orders below it.
constexpr double kSimulationTolerance = 1e-6;

Measurement grid(const Job& job) {
  LiveModel live(job);
  std::map<std::pair<std::string, double>, std::unique_ptr<MujocoFamily>> families;
  std::mt19937_64 generator(job.seed());
  std::uniform_real_distribution<double> rate(-0.5, 0.5);
  double worst_simulation = 0.0, worst_momentum = 0.0;
  int simulations = 0;
  auto measure = [&](const GridCombination& combination, const std::vector<double>& alphas) {
    const double mass_key = combination.base_mass ? *combination.base_mass : -1.0;
    auto& slot = families[{combination.law, mass_key}];
    if (!slot) {
      ScaledArmOptions options;
      options.law = mass_law_exponents(combination.law);
      options.base_mass = combination.base_mass;
      slot = std::make_unique<MujocoFamily>(family_for_job(job, live.arm, options));
    }
    MujocoFamily& family = *slot;
    const LegMeasurement leg =
        combination.leg == Leg::kFixedBend
            ? fixed_bend_leg(family, alphas, combination.standoff)
            : fixed_standoff_leg(family, alphas, live.arm.evaluate(combination.standoff).camera,
                                 combination.standoff);
    std::vector<GridPoint> points(alphas.size());
    for (std::size_t i = 0; i < alphas.size(); ++i) {
      if (!leg.ok[i]) continue;
      MujocoArm& arm = family.at(alphas[i]);
      const ArmQuantities q = arm.evaluate(leg.q[i]);
      const double star = smallest_singular_value(arm.generalized_jacobian(leg.q[i]));
      points[i] = {true, q.sigma_min_J, q.sigma_min_gamma, q.norm_Jv_bar / q.norm_J, star};
      JointAngles qdot(leg.q[i].size());
      for (double& v : qdot) v = rate(generator);
      const FreeFloatingSimulation run = free_floating_simulation(arm, leg.q[i], qdot);
      worst_simulation = std::max(worst_simulation, run.relative_error);
      worst_momentum = std::max(worst_momentum, run.momentum);
      ++simulations;
    }
    return points;
  };
  Measurement out = measure_grid(job, measure);
  const JointAngles reference = job.has("standoffs") ? job.standoff_list_param("standoffs")[0]
                                                     : job.standoff_param("standoff");
  // The α = 1 check on the first law with the model's own base mass (an override differs).
  ScaledArmOptions unchanged_options;
  unchanged_options.law = mass_law_exponents(families.begin()->first.first);
  MujocoFamily unchanged = family_for_job(job, live.arm, unchanged_options);
  out.checks.push_back(writer_check(live, unchanged, reference, job));
  out.checks.push_back(check(
      "J* by simulation: from rest, zero gravity, free base, hinges driven by MuJoCo (RK4, 100 "
      "steps of 1e-4 s); the camera twist equals J*.qdot",
      simulations > 0 && worst_simulation <= kSimulationTolerance,
      "max relative |twist - J*.qdot| " + short_number(worst_simulation) + " over " +
          std::to_string(simulations) + " simulations (tolerance " +
          short_number(kSimulationTolerance) + "); max base momentum " +
          short_number(worst_momentum)));
  out.notes["computing_path"] =
      "MuJoCo Jacobians on the self-written scaled MJCF; J* from mj_fullM and mj_jacSite; "
      "Eigen JacobiSVD; own damped least squares IK on the fixed-standoff leg";
  out.notes["ik"] = "numerical (damped least squares on MuJoCo's J)";
  return out;
}

std::optional<std::array<double, 2>> reach_of(const std::optional<ArmDescription>& d) {
  if (!d) return std::nullopt;
  return std::array<double, 2>{d->dh[2].a / d->dh[1].a, d->dh[4].d / d->dh[1].a};
}

Measurement neutral_cause_mujoco(const Job& job) {
  LiveModel live(job);
  Measurement out = neutral_cause(
      job, live.arm.joints(),
      [&](const JointAngles& q) { return live.arm.evaluate(q).sigma_min_J; },
      reach_of(live.description));
  out.checks.push_back(jacobian_check(live.arm, JointAngles(live.arm.joints(), 0.0), job));
  out.notes["computing_path"] = "MuJoCo mj_jacSite on the job's model, Eigen JacobiSVD";
  return out;
}

Measurement elbow_constant_mujoco(const Job& job) {
  Measurement out = elbow(job);
  LiveModel live(job);
  journal_determinant(
      job, live.arm.joints(), [&](const JointAngles& q) { return live.arm.evaluate(q).det_J; },
      out);
  return out;
}

// What each study of this engine computes with (agents/PROTOCOL.md §4).
ComputingPath computing_path(const Job& job, Study study) {
  const std::string self = "agents/ffsm_study/study_mujoco.cc";
  const std::string engine = "MuJoCo (mj_jacSite, mj_jacSubtreeCom; Eigen JacobiSVD)";
  switch (study) {
    case Study::kNeutral:
      return computing_path_of(job, engine, "params.alpha x params.mass_laws at q = 0",
                               "none: one value per alpha and law", computing_sources({self}));
    case Study::kDeterminant:
      return computing_path_of(
          job, engine,
          "params.samples configurations uniform in (-pi, pi]^6 per alpha (mt19937_64, seed " +
              std::to_string(job.seed()) + "), |s3 s5| >= 0.05",
          "least squares of det J/(s3 s5) on (c2, c23, s234) by Eigen JacobiSVD",
          computing_sources({self}), "linear (lengths alone decide det J)");
    case Study::kElbow:
    case Study::kElbowConstant: {
      ComputingPath path = computing_path_of(
          job, engine,
          "theta3 grid of params (deg), other joints at params.posture; floor crossings by "
          "0.25 deg bracketing and the Illinois method (modified regula falsi) to a bracket of "
          "1e-12 rad on sigma_min(J)",
          study == Study::kElbow ? "none; floor = max over both sides"
                                 : "none; floor = max over both sides; determinant in the "
                                   "journal's angles by least squares (journal_studies.cc)",
          study == Study::kElbow
              ? computing_sources({self})
              : computing_sources({self, "agents/ffsm_study/journal_studies.cc"}),
          "not used (the job's model, alpha = 1)");
      path.standoff = "params.posture";
      return path;
    }
    case Study::kOverfold: {
      ComputingPath path = computing_path_of(
          job, engine,
          "params.alpha grid for the series; the peak by its own continuation from alpha = 1 in "
          "steps of 0.01 and bisection on the slope's sign to a bracket of 1e-7 (reported "
          "tolerance 1e-6), independent of the grid",
          "none: one value per alpha; beyond the peak: alpha* and the grid beyond it",
          computing_sources({self, "agents/common/mujoco_ik.cc"}));
      path.other = {{"ik", "own damped least squares on MuJoCo's J, branch continuation"}};
      return path;
    }
    case Study::kGrid:
      return computing_path_of(
          job, engine,
          "params.alpha over mass laws x base masses x standoffs x legs (agents/ffsm_study/"
          "grid.cc); J* checked by simulation",
          "min and max over the grid per alpha (grid.cc); star_net_gain the minimum ratio",
          computing_sources({self, "agents/ffsm_study/grid.cc", "agents/common/mujoco_ik.cc",
                             "agents/common/mujoco_free_floating.cc"}),
          "linear");
    case Study::kNeutralCause:
      return computing_path_of(
          job, engine,
          "random configurations of each zero family and off it, random walks from q = 0 "
          "(mt19937_64, seed " +
              std::to_string(job.seed()) + ")",
          "max, min, medians and rank correlations (agents/ffsm_study/journal_studies.cc)",
          computing_sources({self, "agents/ffsm_study/journal_studies.cc"}),
          "not used (the job's model, alpha = 1)");
  }
  return {};
}

Measurement measure_study(const Job& job, Study study) {
  switch (study) {
    case Study::kNeutral:
      return neutral(job);
    case Study::kDeterminant:
      return determinant(job);
    case Study::kElbow:
      return elbow(job);
    case Study::kOverfold:
      return overfold(job);
    case Study::kGrid:
      return grid(job);
    case Study::kNeutralCause:
      return neutral_cause_mujoco(job);
    case Study::kElbowConstant:
      return elbow_constant_mujoco(job);
  }
  return {};
}

}  // namespace

Measurement measure_mujoco(const Job& job, Study study) {
  Measurement out = measure_study(job, study);
  out.computing_path = computing_path(job, study);
  return out;
}

}  // namespace proofline::agents::study
