#include "agents/resolved_rate/closed_loop.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "src/common/angles.h"

namespace proofline::agents::resolved_rate {
namespace {

double positive_param(const Job& job, const std::string& key) {
  const double value = job.number_param(key);
  if (!(value > 0.0))
    job.fail_param(key, "expected a positive number, found " + short_number(value));
  return value;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

Controller controller_of(const Job& job) {
  Controller c;
  c.gain = positive_param(job, "gain");
  c.damping = job.number_param("damping");
  if (c.damping < 0.0) {
    job.fail_param("damping", "expected a number >= 0, found " + short_number(c.damping));
  }
  c.max_joint_speed = positive_param(job, "max_joint_speed");
  c.duration = positive_param(job, "duration");
  c.sample_every = positive_param(job, "sample_every");
  if (c.sample_every > c.duration) {
    job.fail_param("sample_every", "expected at most the duration " + short_number(c.duration) +
                                       " s, found " + short_number(c.sample_every));
  }
  return c;
}

std::vector<JointAngles> initial_postures(const Job& job, int joints) {
  std::vector<JointAngles> postures;
  if (job.has("initial_postures")) {
    const JsonReader list = job.param("initial_postures");
    list.expect_array("a non-empty array of postures");
    if (list.size() == 0) list.fail_expected("a non-empty array of postures");
    for (std::size_t i = 0; i < list.size(); ++i) {
      JointAngles q = Job::joint_angles_from_json(list[i]);
      if (static_cast<int>(q.size()) != joints) {
        list[i].fail_expected(std::to_string(joints) + " angles (one per hinge of the model)");
      }
      postures.push_back(std::move(q));
    }
    return postures;
  }
  const int walks = job.positive_int_param("walks", 16);
  const int steps = job.positive_int_param("walk_steps", 50);
  const double step = positive_param(job, "walk_step_rad");
  std::mt19937_64 generator(job.seed());
  std::normal_distribution<double> kick(0.0, step);
  for (int w = 0; w < walks; ++w) {
    JointAngles q(joints, 0.0);
    for (int k = 0; k < steps; ++k) {
      for (double& v : q) v += kick(generator);
    }
    postures.push_back(std::move(q));
  }
  return postures;
}

std::string sampling_description(const Job& job, std::size_t runs) {
  return std::to_string(runs) +
         (job.has("initial_postures")
              ? " given initial postures"
              : " random walks from q = 0 (seed " + std::to_string(job.seed()) + ")") +
         "; the state sampled every params.sample_every s of simulated time";
}

Twist pose_error(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position,
                 const Eigen::Matrix3d& target_rotation, const Eigen::Vector3d& target_position) {
  const Eigen::AngleAxisd rotation_error(rotation.transpose() * target_rotation);
  Twist e;
  e.head<3>() = rotation.transpose() * (target_position - position);
  e.tail<3>() = rotation_error.angle() * rotation_error.axis();
  return e;
}

Eigen::VectorXd commanded_rates(const Jacobian& j_star, const Twist& error,
                                const Controller& controller) {
  Eigen::Matrix<double, 6, 6> gram = j_star * j_star.transpose();
  gram.diagonal().array() += controller.damping * controller.damping;
  Eigen::VectorXd rates = controller.gain * (j_star.transpose() * gram.ldlt().solve(error));
  const double speed = rates.norm();
  if (speed > controller.max_joint_speed) rates *= controller.max_joint_speed / speed;
  return rates;
}

double abs_wrapped_degrees(double radians) {
  return std::abs(std::remainder(radians, 2.0 * kPi)) / kDegree;
}

int steps_per_sample(const Controller& controller, double dt) {
  return std::max(1, static_cast<int>(std::lround(controller.sample_every / dt)));
}

int total_steps(const Controller& controller, double dt) {
  const int every = steps_per_sample(controller, dt);
  return every * static_cast<int>(std::floor(controller.duration / (every * dt) + 1e-9));
}

Measurement aggregate(const std::vector<History>& runs, double com_tolerance,
                      const std::string& com_check_name) {
  Measurement out;
  const std::vector<double>& t = runs.front().t;
  std::vector<double> elbow(t.size()), error(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::vector<double> e_at, err_at;
    for (const History& run : runs) {
      e_at.push_back(run.elbow_abs_deg[i]);
      err_at.push_back(run.task_error[i]);
    }
    elbow[i] = median(e_at);
    error[i] = median(err_at);
  }
  out.metrics["elbow_abs_deg"] = series("t", t, elbow);
  out.metrics["task_error"] = series("t", t, error);

  double worst_drift = 0.0;
  nlohmann::json per_run = nlohmann::json::array();
  for (const History& run : runs) {
    worst_drift = std::max(worst_drift, run.com_drift);
    per_run.push_back({{"initial_elbow_abs_deg", number_or_null(run.elbow_abs_deg.front())},
                       {"final_elbow_abs_deg", number_or_null(run.elbow_abs_deg.back())},
                       {"final_task_error", number_or_null(run.task_error.back())}});
  }
  out.checks.push_back(check(com_check_name, worst_drift <= com_tolerance,
                             "max |p_com(T) - p_com(0)| " + short_number(worst_drift) + " m over " +
                                 std::to_string(runs.size()) + " runs (tolerance " +
                                 short_number(com_tolerance) + " m)"));
  out.notes["runs"] = per_run;
  return out;
}

}  // namespace proofline::agents::resolved_rate
