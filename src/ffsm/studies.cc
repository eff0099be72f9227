#include "src/ffsm/studies.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "src/common/angles.h"
#include "src/ffsm/conditioning.h"
#include "src/ffsm/kinematics.h"
#include "src/ffsm/ur_ik.h"

namespace proofline::ffsm {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

void push_sigma(LegSeries& leg, double alpha, const Model& scaled, const JointVector& q,
                int elbow_joint, const SigmaMinima& sigma, bool ok, std::string note) {
  leg.alpha.push_back(alpha);
  leg.ok.push_back(ok);
  leg.note.push_back(std::move(note));
  leg.q.push_back(q);
  leg.abs_sin_theta3.push_back(std::abs(std::sin(q[elbow_joint])));
  leg.sigma_min_J.push_back(ok ? sigma.J : kNan);
  leg.sigma_min_J_plus.push_back(ok ? sigma.J_plus : kNan);
  leg.sigma_min_gamma.push_back(ok ? sigma.gamma : kNan);
  leg.gamma_over_arm.push_back(ok ? sigma.gamma / sigma.J : kNan);
  leg.total_mass.push_back(scaled.total_mass());
}

double sigma_min_arm(const Model& model, Data& data, const JointVector& q) {
  forward_kinematics(model, data, Pose::identity(), q);
  const ArmJacobian j = frame_jacobian(model, data, ReferenceFrame::LOCAL);
  if (model.joints() == 6) return sigma_min(Matrix6(j));
  const SingularValues s = singular_values(j);
  return s(s.size() - 1);
}

// The first θ3 (stepping from 0 by `step`, sign of step) where σ_min(J) reaches
// `floor`, refined by bisection; NaN when it never does within π.
double floor_crossing(const Model& model, Data& data, JointVector q, int elbow, double floor,
                      double step) {
  auto excess = [&](double theta3) {
    q[elbow] = theta3;
    return sigma_min_arm(model, data, q) - floor;
  };
  if (excess(0.0) >= 0.0) return 0.0;
  double inside = 0.0;  // excess < 0
  for (double theta = step; std::abs(theta) <= kPi + 1e-12; theta += step) {
    if (excess(theta) >= 0.0) {
      double outside = theta;
      while (std::abs(outside - inside) > 1e-12) {
        const double middle = 0.5 * (inside + outside);
        (excess(middle) >= 0.0 ? outside : inside) = middle;
      }
      return outside;
    }
    inside = theta;
  }
  return kNan;
}

UrGeometry require_ur_geometry(const Model& model, const char* what) {
  UrGeometryRecovery recovery = ur_geometry_from_model(model);
  if (!recovery.ok) throw std::invalid_argument(std::string(what) + ": " + recovery.reason);
  return recovery.geometry;
}

}  // namespace

std::vector<double> default_alpha_grid() { return {1.0, 1.18, 1.4, 1.7, 2.0}; }

JointVector default_posture() {
  JointVector q(6);
  q << 0.0, -1.0, std::asin(0.343), -1.0, 1.2, 0.0;
  return q;
}

JointVector default_posture(int joints) {
  if (joints == 6) return default_posture();
  const double pattern[6] = {0.0, -1.0, std::asin(0.343), -1.0, 1.2, 0.0};
  JointVector q(joints);
  for (int j = 0; j < joints; ++j) q[j] = j < 6 ? pattern[j] : 0.3 * (j % 2 == 0 ? 1.0 : -1.0);
  return q;
}

void check_joint_index(const Model& model, int joint, const std::string& what) {
  if (joint < 0 || joint >= model.joints()) {
    throw std::invalid_argument("expected " + what + " to be a joint index 0.." +
                                std::to_string(model.joints() - 1) + ", got " +
                                std::to_string(joint));
  }
}

std::vector<JointVector> default_standoff_postures(int joints, int elbow_joint) {
  if (elbow_joint < 0 || elbow_joint >= joints) {
    throw std::invalid_argument("expected the elbow joint to be a joint index 0.." +
                                std::to_string(joints - 1) + ", got " +
                                std::to_string(elbow_joint));
  }
  JointVector folded = default_posture(joints);
  folded[elbow_joint] = 1.2;
  JointVector extended = default_posture(joints);
  extended[elbow_joint] = 0.15;
  return {default_posture(joints), folded, extended};
}

void check_alpha_grid(const std::vector<double>& alphas, const std::string& what) {
  if (alphas.empty())
    throw std::invalid_argument("expected a non-empty " + what + " grid, got none");
  for (std::size_t i = 0; i < alphas.size(); ++i) {
    if (!(std::isfinite(alphas[i]) && alphas[i] > 0.0)) {
      throw std::invalid_argument("expected " + what + "[" + std::to_string(i) +
                                  "] > 0 and finite, got " + number_text(alphas[i]));
    }
  }
}

Pose standoff_of(const Model& model, const JointVector& q) {
  Data data;
  forward_kinematics(model, data, Pose::identity(), q);
  return data.frame_pose;
}

LegSeries fixed_bend_leg(const Model& model, const FixedBendParameters& parameters) {
  check_alpha_grid(parameters.alphas);
  check_joint_index(model, parameters.elbow_joint, "the elbow joint");
  LegSeries leg;
  Data data;
  for (double alpha : parameters.alphas) {
    const Model scaled = scale(model, alpha, parameters.family.mass_law, parameters.family.options);
    const SigmaMinima sigma = evaluate_sigma_min(scaled, data, Pose::identity(), parameters.q);
    push_sigma(leg, alpha, scaled, parameters.q, parameters.elbow_joint, sigma, true,
               "joint angles held");
  }
  return leg;
}

LegSeries fixed_standoff_leg(const Model& model, const FixedStandoffParameters& parameters) {
  check_alpha_grid(parameters.alphas);
  check_joint_index(model, parameters.elbow_joint, "the elbow joint");
  bool closed_form = false;
  if (parameters.method != IkMethod::kNumerical) {
    const UrGeometryRecovery recovery = ur_geometry_from_model(model);
    if (!recovery.ok && parameters.method == IkMethod::kClosedForm) {
      throw std::invalid_argument("closed-form IK: " + recovery.reason);
    }
    closed_form = recovery.ok;
  }
  LegSeries leg;
  Data data;
  JointVector previous = parameters.reference;
  for (double alpha : parameters.alphas) {
    const Model scaled = scale(model, alpha, parameters.family.mass_law, parameters.family.options);
    bool ok = false;
    std::string note;
    JointVector q = previous;
    if (closed_form) {
      const UrGeometry geometry = require_ur_geometry(scaled, "closed-form IK");
      const auto solutions = ur_inverse(geometry, parameters.standoff, previous[5]);
      const int best = nearest_solution(solutions, previous);
      if (best >= 0) {
        ok = true;
        q = solutions[best].q;
        note = "closed form, " + solutions[best].branch.name();
      } else {
        note = "closed form: " + solutions[0].reason;
      }
    } else {
      const IkSummary summary =
          solve_ik(scaled, data, parameters.standoff, previous, parameters.ik_options);
      ok = summary.converged;
      q = summary.q;
      note = "numerical: " + summary.brief_report();
    }
    SigmaMinima sigma;
    if (ok) {
      sigma = evaluate_sigma_min(scaled, data, Pose::identity(), q);
      previous = q;
    }
    push_sigma(leg, alpha, scaled, q, parameters.elbow_joint, sigma, ok, std::move(note));
  }
  return leg;
}

ElbowStudy elbow_study(const Model& model, const ElbowStudyParameters& parameters) {
  if (!(std::isfinite(parameters.sigma_floor) && parameters.sigma_floor > 0.0)) {
    throw std::invalid_argument("expected a σ floor > 0 and finite, got " +
                                number_text(parameters.sigma_floor));
  }
  check_joint_index(model, parameters.elbow_joint, "the elbow joint");
  ElbowStudy sweep;
  sweep.theta3 = parameters.theta3;
  if (sweep.theta3.empty()) {
    constexpr int kPoints = 241;
    for (int i = 0; i < kPoints; ++i) {
      sweep.theta3.push_back(-kPi / 6 + (kPi / 3) * i / (kPoints - 1));
    }
  }
  Data data;
  JointVector q = parameters.q;
  double sum = 0.0;
  int counted = 0;
  sweep.k_min = std::numeric_limits<double>::infinity();
  sweep.k_max = -std::numeric_limits<double>::infinity();
  for (double theta3 : sweep.theta3) {
    if (!std::isfinite(theta3)) {
      throw std::invalid_argument("expected finite θ3 samples, got " + number_text(theta3));
    }
    q[parameters.elbow_joint] = theta3;
    const double sigma = sigma_min_arm(model, data, q);
    const double abs_sin = std::abs(std::sin(theta3));
    sweep.sigma_min_J.push_back(sigma);
    sweep.ratio.push_back(abs_sin > 1e-12 ? sigma / abs_sin : kNan);
    if (abs_sin >= parameters.min_abs_sin_for_k) {
      const double ratio = sigma / abs_sin;
      sum += ratio;
      ++counted;
      sweep.k_min = std::min(sweep.k_min, ratio);
      sweep.k_max = std::max(sweep.k_max, ratio);
    }
  }
  sweep.k = counted > 0 ? sum / counted : kNan;
  sweep.spread = counted > 0 ? (sweep.k_max - sweep.k_min) / sweep.k : kNan;
  constexpr double kScanStep = kPi / 720.0;
  sweep.theta3_floor_positive = floor_crossing(model, data, parameters.q, parameters.elbow_joint,
                                               parameters.sigma_floor, kScanStep);
  sweep.theta3_floor_negative = floor_crossing(model, data, parameters.q, parameters.elbow_joint,
                                               parameters.sigma_floor, -kScanStep);
  sweep.abs_theta3_floor =
      std::max(sweep.theta3_floor_positive, -sweep.theta3_floor_negative);  // NaN propagates
  if (std::isnan(sweep.theta3_floor_positive) || std::isnan(sweep.theta3_floor_negative)) {
    sweep.abs_theta3_floor = kNan;
  }
  sweep.abs_theta3_floor_from_k =
      parameters.sigma_floor <= sweep.k ? std::asin(parameters.sigma_floor / sweep.k) : kNan;
  return sweep;
}

NeutralStudy neutral_study(const Model& model, const NeutralStudyParameters& parameters) {
  check_alpha_grid(parameters.alphas);
  NeutralStudy scan;
  Data data;
  for (MassLaw law : parameters.laws) {
    for (double alpha : parameters.alphas) {
      const Model scaled = scale(model, alpha, law, parameters.options);
      const Conditioning c =
          evaluate_conditioning(scaled, data, Pose::identity(), JointVector::Zero(model.joints()));
      scan.law.push_back(law);
      scan.alpha.push_back(alpha);
      scan.det_J.push_back(c.det_J.value_or(kNan));
      scan.sigma_min_J.push_back(c.sigma_min_J);
      scan.sigma_min_J_plus.push_back(c.sigma_min_J_plus);
      scan.sigma_min_gamma.push_back(c.sigma_min_gamma);
    }
  }
  return scan;
}

DeterminantFactors determinant_factors(const Model& model,
                                       const DeterminantParameters& parameters) {
  check_alpha_grid(parameters.alphas);
  if (parameters.samples < 3) {
    throw std::invalid_argument("expected at least 3 samples, got " +
                                std::to_string(parameters.samples));
  }
  DeterminantFactors result;
  Data data;
  std::mt19937_64 rng(parameters.seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (double alpha : parameters.alphas) {
    const Model scaled = scale(model, alpha, parameters.family.mass_law, parameters.family.options);
    const UrGeometry geometry = require_ur_geometry(scaled, "determinant factors");
    Eigen::Matrix<double, Eigen::Dynamic, 3> features(parameters.samples, 3);
    Eigen::VectorXd quotient(parameters.samples);
    int used = 0;
    for (int s = 0; s < parameters.samples; ++s) {
      JointVector q(6);
      for (int j = 0; j < 6; ++j) q[j] = angle(rng);
      const double s3_s5 = std::sin(q[2]) * std::sin(q[4]);
      if (std::abs(s3_s5) < parameters.min_abs_s3_s5) continue;
      forward_kinematics(scaled, data, Pose::identity(), q);
      const double det = frame_jacobian(scaled, data, ReferenceFrame::LOCAL).determinant();
      features.row(used) << std::cos(q[1]), std::cos(q[1] + q[2]), std::sin(q[1] + q[2] + q[3]);
      quotient[used] = det / s3_s5;
      ++used;
    }
    if (used < 3) {
      throw std::invalid_argument("determinant factors: only " + std::to_string(used) +
                                  " usable samples at α = " + number_text(alpha));
    }
    const auto x = features.topRows(used);
    const auto y = quotient.head(used);
    const Eigen::Vector3d beta = x.colPivHouseholderQr().solve(y);
    const UrDhParameters& dh = geometry.dh;
    result.alpha.push_back(alpha);
    result.constant.push_back(beta[0]);
    result.coefficient_c23.push_back(beta[1] / beta[0]);
    result.coefficient_s234.push_back(beta[2] / beta[0]);
    result.expected_constant.push_back(dh.a2 * dh.a2 * dh.a3);
    result.expected_c23.push_back(dh.a3 / dh.a2);
    result.expected_s234.push_back(dh.d5 / dh.a2);
    result.relative_residual.push_back((x * beta - y).norm() / y.norm());
    result.samples_used.push_back(used);
    result.max_coefficient_error =
        std::max({result.max_coefficient_error,
                  std::abs(result.coefficient_c23.back() - result.expected_c23.back()),
                  std::abs(result.coefficient_s234.back() - result.expected_s234.back())});
  }
  return result;
}

ComBound com_bound(const Model& model, const ComBoundParameters& parameters) {
  check_alpha_grid(parameters.alphas);
  const std::vector<JointVector> postures =
      parameters.standoff_postures.empty()
          ? default_standoff_postures(model.joints(), std::min(2, model.joints() - 1))
          : parameters.standoff_postures;
  ComBound bound;
  bound.min_gamma_ratio = std::numeric_limits<double>::infinity();
  bound.max_gamma_ratio = -std::numeric_limits<double>::infinity();
  Data data;
  for (std::size_t p = 0; p < postures.size(); ++p) {
    FixedStandoffParameters leg_parameters;
    leg_parameters.alphas = parameters.alphas;
    leg_parameters.standoff = standoff_of(model, postures[p]);
    leg_parameters.reference = postures[p];
    leg_parameters.method = parameters.method;
    leg_parameters.family.options = parameters.options;
    for (MassLaw law : parameters.laws) {
      leg_parameters.family.mass_law = law;
      const LegSeries leg = fixed_standoff_leg(model, leg_parameters);
      for (std::size_t i = 0; i < leg.alpha.size(); ++i) {
        bound.standoff.push_back(static_cast<int>(p));
        bound.law.push_back(law);
        bound.alpha.push_back(leg.alpha[i]);
        bound.ok.push_back(leg.ok[i]);
        if (!leg.ok[i]) {
          bound.com_ratio.push_back(kNan);
          bound.gamma_ratio.push_back(kNan);
          continue;
        }
        const Model scaled = scale(model, leg.alpha[i], law, parameters.options);
        const Conditioning c = evaluate_conditioning(scaled, data, Pose::identity(), leg.q[i]);
        bound.com_ratio.push_back(c.norm_Jv_bar / c.norm_J);
        bound.gamma_ratio.push_back(c.sigma_min_gamma / c.sigma_min_J);
        bound.max_com_ratio = std::max(bound.max_com_ratio, bound.com_ratio.back());
        bound.min_gamma_ratio = std::min(bound.min_gamma_ratio, bound.gamma_ratio.back());
        bound.max_gamma_ratio = std::max(bound.max_gamma_ratio, bound.gamma_ratio.back());
      }
    }
  }
  return bound;
}

}  // namespace proofline::ffsm
