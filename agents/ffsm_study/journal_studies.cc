#include "agents/ffsm_study/journal_studies.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "src/common/angles.h"
#include "src/common/error.h"

namespace proofline::agents::study {
namespace {

void require_six_joints(const Job& job, int joints, const std::string& what) {
  if (joints != 6) {
    throw InputError(job.model_path() + ": expected a six-joint arm (" + what +
                     " reads theta3 and theta5 as joints 3 and 5 of the journal's six-joint "
                     "arm), found " +
                     std::to_string(joints) + " joints");
  }
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double> values) {
  if (values.empty()) return kNan;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Ranks 1..n of `values`, ties given their average rank.
std::vector<double> ranks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> rank(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = 0.5 * static_cast<double>(i + j) + 1.0;
    i = j + 1;
  }
  return rank;
}

// Spearman's rank correlation: Pearson's correlation of the ranks; NaN for fewer than
// three points or a constant input.
double rank_correlation(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 3) return kNan;
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double mean = 0.5 * static_cast<double>(x.size() + 1);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  return sxx > 0.0 && syy > 0.0 ? sxy / std::sqrt(sxx * syy) : kNan;
}

double reach_factor(const JointAngles& q, const std::array<double, 2>& r) {
  return std::cos(q[1]) + r[0] * std::cos(q[1] + q[2]) + r[1] * std::sin(q[1] + q[2] + q[3]);
}

}  // namespace

Measurement neutral_cause(const Job& job, int joints, const SigmaAt& sigma,
                          const std::optional<std::array<double, 2>>& reach) {
  require_six_joints(job, joints, "the neutral-cause study");
  const int samples = job.positive_int_param("samples", 200);
  const double escape = job.number_param("escape_deg") * kDegree;
  const int walks = job.positive_int_param("walks", 200);
  const int steps = job.positive_int_param("walk_steps", 50);
  const double step = job.number_param("walk_step_rad");
  std::mt19937_64 generator(job.seed());
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  auto random_q = [&] {
    JointAngles q(6);  // the journal's six-joint arm
    for (double& v : q) v = angle(generator);
    return q;
  };

  double zero_set = 0.0;
  int reach_points = 0;
  for (int s = 0; s < samples; ++s) {
    JointAngles q = random_q();
    q[2] = 0.0;
    zero_set = std::max(zero_set, sigma(q));
    q = random_q();
    q[4] = 0.0;
    zero_set = std::max(zero_set, sigma(q));
    if (reach) {
      // θ4 with r5·sin(θ2+θ3+θ4) = −(c2 + r3·c23), where that has a solution.
      q = random_q();
      const double target = -(std::cos(q[1]) + (*reach)[0] * std::cos(q[1] + q[2])) / (*reach)[1];
      if (std::abs(target) <= 1.0) {
        q[3] = std::asin(target) - q[1] - q[2];
        zero_set = std::max(zero_set, sigma(q));
        ++reach_points;
      }
    }
  }
  double off_zero = std::numeric_limits<double>::infinity();
  int off_points = 0;
  for (int s = 0; s < samples * 50 && off_points < samples; ++s) {
    const JointAngles q = random_q();
    const double product =
        std::sin(q[2]) * std::sin(q[4]) * (reach ? reach_factor(q, *reach) : 1.0);
    if (std::abs(product) < 0.05) continue;
    off_zero = std::min(off_zero, sigma(q));
    ++off_points;
  }

  JointAngles only3(6, 0.0), only5(6, 0.0);  // the journal's six-joint arm
  only3[2] = escape;
  only5[4] = escape;
  std::normal_distribution<double> kick(0.0, step);
  std::vector<double> end, reset3, reset5, sin3, sin5;
  for (int w = 0; w < walks; ++w) {
    JointAngles q(6, 0.0);  // the journal's six-joint arm
    for (int k = 0; k < steps; ++k) {
      for (double& v : q) v += kick(generator);
    }
    end.push_back(sigma(q));
    sin3.push_back(std::abs(std::sin(q[2])));
    sin5.push_back(std::abs(std::sin(q[4])));
    JointAngles a = q, b = q;
    a[2] = 0.0;
    b[4] = 0.0;
    reset3.push_back(sigma(a));
    reset5.push_back(sigma(b));
  }

  Measurement out;
  out.metrics["zero_set_sigma"] = number_or_null(zero_set);
  out.metrics["off_zero_sigma"] = number_or_null(off_points > 0 ? off_zero : kNan);
  out.metrics["escape_theta3_only"] = number_or_null(sigma(only3));
  out.metrics["escape_theta5_only"] = number_or_null(sigma(only5));
  out.metrics["walk_sigma"] = number_or_null(median(end));
  out.metrics["walk_theta3_reset"] = number_or_null(median(reset3));
  out.metrics["walk_theta5_reset"] = number_or_null(median(reset5));
  out.metrics["walk_rank_corr_theta3"] = number_or_null(rank_correlation(end, sin3));
  out.metrics["walk_rank_corr_theta5"] = number_or_null(rank_correlation(end, sin5));
  out.notes["zero_families"] =
      reach ? "theta3 = 0, theta5 = 0, reach factor = 0 (" + std::to_string(reach_points) +
                  " solvable samples)"
            : std::string("theta3 = 0, theta5 = 0 (the model is not UR-DH form: no reach factor)");
  out.notes["off_zero_samples"] = off_points;
  return out;
}

void journal_determinant(const Job& job, int joints, const SigmaAt& det, Measurement& out) {
  require_six_joints(job, joints, "the elbow-constant study's determinant");
  const int samples = job.positive_int_param("samples", 200);
  std::mt19937_64 generator(job.seed());
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  Eigen::MatrixXd features(samples, 3);
  Eigen::VectorXd quotient(samples);
  int used = 0;
  for (int s = 0; s < samples; ++s) {
    JointAngles phi(6);  // the journal's six-joint arm
    for (double& v : phi) v = angle(generator);
    const double s3_s5 = std::sin(phi[2]) * std::sin(phi[4]);
    if (std::abs(s3_s5) < 0.05) continue;
    const JointAngles q = {phi[0], -phi[1], -phi[2], -phi[3], phi[4], phi[5]};
    features.row(used) << std::cos(phi[1]), std::cos(phi[1] + phi[2]),
        std::sin(phi[1] + phi[2] + phi[3]);
    quotient[used] = det(q) / s3_s5;
    ++used;
  }
  double c = kNan, r3 = kNan, r5 = kNan, residual = kNan;
  if (used >= 3) {
    const Eigen::MatrixXd x = features.topRows(used);
    const Eigen::VectorXd y = quotient.head(used);
    const Eigen::Vector3d beta =
        Eigen::JacobiSVD<Eigen::MatrixXd>(x, Eigen::ComputeThinU | Eigen::ComputeThinV).solve(y);
    c = beta[0];
    r3 = beta[1] / beta[0];
    r5 = beta[2] / beta[0];
    residual = (x * beta - y).norm() / y.norm();
  }
  out.metrics["journal_det_constant"] = number_or_null(c);
  out.metrics["journal_reach_c23"] = number_or_null(r3);
  out.metrics["journal_reach_s234"] = number_or_null(r5);
  out.metrics["journal_det_fit_residual"] = number_or_null(residual);
  out.notes["journal_angles"] =
      "phi2, phi3, phi4 = -q2, -q3, -q4; phi1, phi5, phi6 = q1, q5, q6 (the journal's printed "
      "formula)";
  out.notes["journal_det_samples"] = used;
}

}  // namespace proofline::agents::study
