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

#include "agents/common/configurations.h"
#include "agents/common/leg_measurement.h"
#include "agents/common/mujoco_fidelity.h"
#include "agents/common/mujoco_free_floating.h"
#include "agents/common/mujoco_legs.h"
#include "agents/common/mujoco_scaled_model.h"
#include "agents/ffsm_study/grid.h"
#include "agents/ffsm_study/journal_studies.h"
#include "agents/ffsm_study/study.h"
#include "src/common/angles.h"
#include "src/common/input_error.h"

namespace proofline::agents::study {
namespace {

using namespace mujoco_path;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The job's model through MuJoCo: the arm (with the job's frame) and, for a DH-form
// model, its description (the DH writer's input and the determinant's expected values).
struct LiveModel {
  explicit LiveModel(const Job& job) : arm(live_arm(job)) {
    try {
      description = describe_arm(arm.model(), job.model_path());
    } catch (const InputError&) {
      description.reset();  // not DH form: the in-place scaling, no DH table
    }
  }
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

Measurement determinant(const Job& job) {
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const int samples = job.positive_int_param("samples", 200);
  LiveModel live(job);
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

// σ_min(J) − floor along θ3 (rad), the other joints at the posture.
double excess(MujocoArm& arm, JointAngles q, int elbow, double theta3, double floor) {
  q[elbow] = theta3;
  return arm.evaluate(q).sigma_min_J - floor;
}

// The first θ3 from 0 in the direction of `direction` (±1) where σ_min(J) reaches
// the floor: bracketed by 0.25° steps, then bisection to 1e-12 rad; NaN within π never.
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
    while (std::abs(above - below) > 1e-12) {
      const double middle = 0.5 * (above + below);
      (excess(arm, posture, elbow, middle, floor) >= 0.0 ? above : below) = middle;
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
    job.fail_param("ik",
                   "expected \"numerical\" with engine "
                   "\"mujoco\" (its IK is its own damped least squares), found \"" +
                       ik + "\"");
  }
  const JointAngles q_ref = job.standoff_param("standoff");
  const std::vector<double> alphas = job.positive_list_param("alpha");
  LiveModel live(job);
  MujocoFamily family = family_of(job, live, study_mass_law(job));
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
      job, [&](const JointAngles& q) { return live.arm.evaluate(q).sigma_min_J; },
      reach_of(live.description));
  out.notes["computing_path"] = "MuJoCo mj_jacSite on the job's model, Eigen JacobiSVD";
  return out;
}

Measurement elbow_constant_mujoco(const Job& job) {
  Measurement out = elbow(job);
  LiveModel live(job);
  journal_determinant(
      job, [&](const JointAngles& q) { return live.arm.evaluate(q).det_J; }, out);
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
    case Study::kGrid:
      return grid(job);
    case Study::kNeutralCause:
      return neutral_cause_mujoco(job);
    case Study::kElbowConstant:
      return elbow_constant_mujoco(job);
  }
  return {};
}

}  // namespace proofline::agents::study
