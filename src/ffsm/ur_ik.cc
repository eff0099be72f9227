#include "src/ffsm/ur_ik.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "src/common/angles.h"
#include "src/ffsm/data.h"
#include "src/ffsm/kinematics.h"
#include "src/ffsm/ur_dh.h"

namespace proofline::ffsm {
namespace {

// Tolerance of the structural checks on a DH table (m, rad).
constexpr double kStructureTolerance = 1e-9;
// A cosine this far beyond ±1 is rounding and is clamped; farther is out of reach.
constexpr double kCosineSlack = 1e-10;
// Below this |sin θ5| the wrist is singular and θ6 is taken from the hint.
constexpr double kWristSingular = 1e-10;

// Rz(θ)·Tz(d)·Tx(a)·Rx(α).
Pose dh_transform(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Pose pose;
  pose.rotation << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca;
  pose.translation << a * ct, a * st, d;
  return pose;
}

std::string format_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

// acos of a cosine that may exceed ±1 by rounding; false when it is really out of range.
bool clamped_acos(double cosine, double* angle) {
  if (!std::isfinite(cosine) || std::abs(cosine) > 1.0 + kCosineSlack) return false;
  *angle = std::acos(std::clamp(cosine, -1.0, 1.0));
  return true;
}

double pose_difference(const Pose& a, const Pose& b) {
  return std::max((a.translation - b.translation).cwiseAbs().maxCoeff(),
                  (a.rotation - b.rotation).cwiseAbs().maxCoeff());
}

}  // namespace

double wrap_angle(double angle) {
  double wrapped = std::remainder(angle, 2.0 * kPi);  // [−π, π]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

std::string UrBranch::name() const {
  return std::string(shoulder_right ? "shoulder-right" : "shoulder-left") +
         (elbow_down ? "/elbow-down" : "/elbow-up") +
         (wrist_flipped ? "/wrist-flip" : "/wrist-no-flip");
}

Pose ur_forward(const UrDhParameters& dh, const JointVector& theta) {
  return dh_transform(theta[0], dh.d1, 0.0, kPi / 2) * dh_transform(theta[1], 0.0, dh.a2, 0.0) *
         dh_transform(theta[2], 0.0, dh.a3, 0.0) * dh_transform(theta[3], dh.d4, 0.0, kPi / 2) *
         dh_transform(theta[4], dh.d5, 0.0, -kPi / 2) * dh_transform(theta[5], dh.d6, 0.0, 0.0);
}

std::array<UrIkSolution, 8> ur_inverse(const UrDhParameters& dh, const Pose& t06,
                                       double theta6_hint) {
  std::array<UrIkSolution, 8> solutions;
  for (int i = 0; i < 8; ++i) solutions[i].branch = UrBranch::from_index(i);
  auto fail_where = [&](auto&& selects, const std::string& reason) {
    for (UrIkSolution& s : solutions) {
      if (selects(s.branch) && s.reason.empty()) s.reason = reason;
    }
  };

  const Matrix3& r = t06.rotation;
  const Vector3& p = t06.translation;
  if (!r.allFinite() || !p.allFinite()) {
    fail_where([](const UrBranch&) { return true; }, "the target pose is not finite");
    return solutions;
  }
  // Wrist centre (DH frame 5 origin) and its polar coordinates about the base axis.
  const Vector3 wrist = p - dh.d6 * r.col(2);
  const double radius = std::hypot(wrist.x(), wrist.y());
  if (radius < std::abs(dh.d4) * (1.0 - kCosineSlack) || radius == 0.0) {
    fail_where([](const UrBranch&) { return true; },
               "unreachable: the wrist centre is " + format_number(radius) +
                   " m from the base axis, closer than |d4| = " + format_number(std::abs(dh.d4)) +
                   " m");
    return solutions;
  }
  const double psi = std::atan2(wrist.y(), wrist.x());
  const double shoulder_offset = std::asin(std::clamp(dh.d4 / radius, -1.0, 1.0));

  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const double theta1 =
        wrap_angle(shoulder == 0 ? psi + shoulder_offset : psi + kPi - shoulder_offset);
    const double s1 = std::sin(theta1), c1 = std::cos(theta1);
    double theta5_magnitude = 0.0;
    const double cos5 = (p.x() * s1 - p.y() * c1 - dh.d4) / dh.d6;
    if (!clamped_acos(cos5, &theta5_magnitude)) {
      fail_where([&](const UrBranch& b) { return b.shoulder_right == (shoulder == 1); },
                 "unreachable on this shoulder branch: cos θ5 = " + format_number(cos5) +
                     " is outside [-1, 1]");
      continue;
    }
    for (int wrist_flip = 0; wrist_flip < 2; ++wrist_flip) {
      const double theta5 = wrist_flip == 0 ? theta5_magnitude : -theta5_magnitude;
      const double s5 = std::sin(theta5);
      // n = (−s1, c1, 0) is minus the direction of the parallel axes 2–4:
      // n·x6 = −s5·c6 and n·y6 = s5·s6.
      double theta6 = theta6_hint;
      if (std::abs(s5) > kWristSingular) {
        const double n_x6 = -r(0, 0) * s1 + r(1, 0) * c1;
        const double n_y6 = -r(0, 1) * s1 + r(1, 1) * c1;
        theta6 = std::atan2(n_y6 / s5, -n_x6 / s5);
      }
      // Frame 4 in frame 1: T14 = T01⁻¹ · T06 · (T45·T56)⁻¹.
      const Pose t01 = dh_transform(theta1, dh.d1, 0.0, kPi / 2);
      const Pose t46 =
          dh_transform(theta5, dh.d5, 0.0, -kPi / 2) * dh_transform(theta6, dh.d6, 0.0, 0.0);
      const Pose t14 = t01.inverse() * t06 * t46.inverse();
      const double px = t14.translation.x(), py = t14.translation.y();
      const double cos3 =
          (px * px + py * py - dh.a2 * dh.a2 - dh.a3 * dh.a3) / (2.0 * dh.a2 * dh.a3);
      double theta3_magnitude = 0.0;
      if (!clamped_acos(cos3, &theta3_magnitude)) {
        fail_where(
            [&](const UrBranch& b) {
              return b.shoulder_right == (shoulder == 1) && b.wrist_flipped == (wrist_flip == 1);
            },
            "unreachable on this shoulder/wrist branch: cos θ3 = " + format_number(cos3) +
                " is outside [-1, 1] (the wrist is out of the elbow's reach)");
        continue;
      }
      const double theta234 = std::atan2(t14.rotation(1, 0), t14.rotation(0, 0));
      for (int elbow = 0; elbow < 2; ++elbow) {
        const double theta3 = elbow == 0 ? theta3_magnitude : -theta3_magnitude;
        const double theta2 = std::atan2(py, px) - std::atan2(dh.a3 * std::sin(theta3),
                                                              dh.a2 + dh.a3 * std::cos(theta3));
        UrIkSolution& s = solutions[UrBranch{shoulder == 1, wrist_flip == 1, elbow == 1}.index()];
        s.valid = true;
        s.q << theta1, wrap_angle(theta2), wrap_angle(theta3),
            wrap_angle(theta234 - theta2 - theta3), wrap_angle(theta5), wrap_angle(theta6);
      }
    }
  }
  return solutions;
}

std::array<UrIkSolution, 8> ur_inverse(const UrGeometry& geometry, const Pose& base_to_frame,
                                       double theta6_hint) {
  return ur_inverse(geometry.dh, geometry.mount.inverse() * base_to_frame, theta6_hint);
}

UrBranch ur_branch_of(const UrDhParameters& dh, const JointVector& q) {
  const Pose t06 = ur_forward(dh, q);
  const Vector3 wrist = t06.translation - dh.d6 * t06.rotation.col(2);
  const double radius = std::hypot(wrist.x(), wrist.y());
  const double psi = std::atan2(wrist.y(), wrist.x());
  const double offset = std::asin(std::clamp(dh.d4 / radius, -1.0, 1.0));
  const double to_left = std::abs(wrap_angle(q[0] - psi - offset));
  const double to_right = std::abs(wrap_angle(q[0] - psi - kPi + offset));
  return UrBranch{to_right < to_left, wrap_angle(q[4]) < 0.0, wrap_angle(q[2]) < 0.0};
}

int nearest_solution(const std::array<UrIkSolution, 8>& solutions, const JointVector& reference) {
  int best = -1;
  double best_distance = 0.0;
  for (int i = 0; i < 8; ++i) {
    if (!solutions[i].valid) continue;
    double squared = 0.0;
    for (int j = 0; j < 6; ++j) {
      const double d = wrap_angle(solutions[i].q[j] - reference[j]);
      squared += d * d;
    }
    if (best < 0 || squared < best_distance) {
      best = i;
      best_distance = squared;
    }
  }
  return best;
}

UrGeometryRecovery ur_geometry_from_model(const Model& model) {
  UrGeometryRecovery recovery;
  DhTable table;
  try {
    table = dh_table_from_model(model);
  } catch (const std::invalid_argument& error) {
    recovery.reason =
        std::string("not a UR-family arm: the model is not in DH form: ") + error.what();
    return recovery;
  }
  const std::array<double, 6> expected_alpha = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};
  for (int i = 0; i < 6; ++i) {
    if (std::abs(wrap_angle(table.alpha[i] - expected_alpha[i])) > kStructureTolerance) {
      recovery.reason = "not a UR-family arm: expected twist α" + std::to_string(i + 1) + " = " +
                        format_number(expected_alpha[i]) + " rad, got " +
                        format_number(table.alpha[i]);
      return recovery;
    }
  }
  struct ZeroEntry {
    const char* name;
    double value;
  };
  const ZeroEntry zeros[] = {{"a1", table.a[0]}, {"d2", table.d[1]}, {"d3", table.d[2]},
                             {"a4", table.a[3]}, {"a5", table.a[4]}, {"a6", table.a[5]}};
  for (const ZeroEntry& entry : zeros) {
    if (std::abs(entry.value) > kStructureTolerance) {
      recovery.reason = std::string("not a UR-family arm: expected ") + entry.name + " = 0, got " +
                        format_number(entry.value) + " m";
      return recovery;
    }
  }
  const ZeroEntry non_zeros[] = {{"a2", table.a[1]}, {"a3", table.a[2]}, {"d6", table.d[5]}};
  for (const ZeroEntry& entry : non_zeros) {
    if (std::abs(entry.value) <= kStructureTolerance) {
      recovery.reason = std::string("not a UR-family arm: expected a non-zero ") + entry.name +
                        ", got " + format_number(entry.value) + " m";
      return recovery;
    }
  }
  UrGeometry geometry;
  geometry.dh = {table.d[0], table.a[1], table.a[2], table.d[3], table.d[4], table.d[5]};
  geometry.mount = table.mount;

  // The table says what the placements are; the FK check says the chain they build
  // is the model's (joint axes, frame, no offsets), independently of how it was read.
  Data data;
  std::mt19937_64 rng(0x5eed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 64; ++trial) {
    JointVector q(6);
    for (int j = 0; j < 6; ++j) q[j] = trial == 0 ? 0.0 : angle(rng);
    forward_kinematics(model, data, Pose::identity(), q);
    const double error =
        pose_difference(data.frame_pose, geometry.mount * ur_forward(geometry.dh, q));
    recovery.max_fk_error = std::max(recovery.max_fk_error, error);
    if (!(error <= kStructureTolerance)) {
      recovery.reason = "not a UR-family arm: the DH chain misses the model's frame pose by " +
                        format_number(error) + " at a test configuration";
      return recovery;
    }
  }
  recovery.ok = true;
  recovery.geometry = geometry;
  return recovery;
}

}  // namespace proofline::ffsm
