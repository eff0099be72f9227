// det J_nu_e against the UR closed form det J = c·(c2 + r3·c23 ± r5·s234)·s3·s5,
// with c = A2²·A3 and r = (A3/A2, D5/A2) measured from MuJoCo's own joint axes of
// the loaded model (line geometry at q = 0), never typed in.
#include <gtest/gtest.h>

#include <cmath>

#include "src/common/angles.h"
#include "src/ffsm/conditioning.h"
#include "src/ffsm/kinematics.h"
#include "src/ffsm/ur_dh.h"
#include "tests/ffsm/mujoco_reference.h"

namespace proofline::ffsm {
namespace {

using testing::MujocoReference;
using testing::RandomConfigurations;

struct Line {
  Vector3 point;
  Vector3 direction;  // unit
};

double distance_between_parallel_lines(const Line& a, const Line& b) {
  const Vector3 d = b.point - a.point;
  return (d - d.dot(a.direction) * a.direction).norm();
}

// Closest point of line a to line b (non-parallel).
Vector3 closest_point(const Line& a, const Line& b) {
  const Vector3 w = a.point - b.point;
  const double ab = a.direction.dot(b.direction);
  const double t = (ab * b.direction.dot(w) - a.direction.dot(w)) / (1.0 - ab * ab);
  return a.point + t * a.direction;
}

struct UrLengths {
  double a2, a3, d5;
};

UrLengths lengths_from_mujoco(MujocoReference& reference) {
  reference.set_state(Pose::identity(), JointVector::Zero(6));
  std::array<Line, 6> axis;
  for (int i = 0; i < 6; ++i) {
    axis[i] = Line{reference.hinge_anchor(i), reference.hinge_axis(i).normalized()};
  }
  UrLengths l;
  l.a2 = distance_between_parallel_lines(axis[1], axis[2]);
  l.a3 = distance_between_parallel_lines(axis[2], axis[3]);
  // D5: along axis 5, between where axis 4 and axis 6 meet it.
  l.d5 = (closest_point(axis[4], axis[3]) - closest_point(axis[4], axis[5])).norm();
  return l;
}

class Determinant : public ::testing::Test {
 protected:
  MujocoReference reference_{testing::default_model_path(), "cam"};
  Data data_;
};

TEST_F(Determinant, FactorsIntoReachElbowAndWristTerms) {
  const UrLengths l = lengths_from_mujoco(reference_);
  const double c = l.a2 * l.a2 * l.a3;
  const double r3 = l.a3 / l.a2;
  const double r5 = l.d5 / l.a2;
  auto closed_form = [&](const JointVector& q, double sign, double wrist_sign) {
    return sign * c *
           (std::cos(q[1]) + r3 * std::cos(q[1] + q[2]) +
            wrist_sign * r5 * std::sin(q[1] + q[2] + q[3])) *
           std::sin(q[2]) * std::sin(q[4]);
  };
  auto det_at = [&](const JointVector& q) {
    forward_kinematics(reference_.model(), data_, Pose::identity(), q);
    return frame_jacobian(reference_.model(), data_, ReferenceFrame::LOCAL).determinant();
  };
  // The two ± of the identity depend on the DH sign conventions: fix them on one
  // configuration, then every other configuration must agree to 1e-12 relative.
  RandomConfigurations random(99);
  const JointVector first = random.joints();
  double best_sign = 1.0, best_wrist = 1.0, best_error = INFINITY;
  for (double sign : {1.0, -1.0}) {
    for (double wrist : {1.0, -1.0}) {
      const double error = std::abs(det_at(first) - closed_form(first, sign, wrist));
      if (error < best_error) best_error = error, best_sign = sign, best_wrist = wrist;
    }
  }
  for (int s = 0; s < 200; ++s) {
    const JointVector q = random.joints();
    const double det = det_at(q);
    EXPECT_NEAR(det, closed_form(q, best_sign, best_wrist), 1e-12 * std::abs(c)) << "sample " << s;
  }
}

TEST_F(Determinant, ReachCoefficientsAreTheShippedLinkLengthRatios) {
  // The journal's constants (0.02080; 0.8752, 0.2969) follow from docs/design.md §3's table.
  const UrLengths l = lengths_from_mujoco(reference_);
  EXPECT_NEAR(l.a2 * l.a2 * l.a3, 0.24365 * 1.18 * 0.24365 * 1.18 * 0.21325 * 1.18, 1e-12);
  EXPECT_NEAR(l.a3 / l.a2, 0.21325 / 0.24365, 1e-12);
  EXPECT_NEAR(l.d5 / l.a2, 0.08535 / (0.24365 * 1.18), 1e-12);
}

TEST_F(Determinant, DhTableOfTheDefaultModelMatchesMujocoGeometry) {
  const UrLengths l = lengths_from_mujoco(reference_);
  const DhTable dh = dh_table_from_model(reference_.model());
  EXPECT_NEAR(std::abs(dh.a[1]), l.a2, 1e-12);
  EXPECT_NEAR(std::abs(dh.a[2]), l.a3, 1e-12);
  EXPECT_NEAR(std::abs(dh.d[4]), l.d5, 1e-12);
  EXPECT_NEAR(dh.alpha[0], kPi / 2, 1e-12);
  EXPECT_NEAR(dh.alpha[3], kPi / 2, 1e-12);
  EXPECT_NEAR(dh.alpha[4], -kPi / 2, 1e-12);
}

TEST_F(Determinant, NeutralConfigurationIsSingular) {
  Data data;
  const Conditioning c =
      evaluate_conditioning(reference_.model(), data, Pose::identity(), JointVector::Zero(6));
  EXPECT_LT(c.sigma_min_gamma, 1e-10);
  EXPECT_LT(c.sigma_min_J, 1e-10);
  const SigmaMinima fast =
      evaluate_sigma_min(reference_.model(), data, Pose::identity(), JointVector::Zero(6));
  EXPECT_LT(fast.gamma, 1e-10);
  EXPECT_LT(fast.J_plus, 1e-10);
}

}  // namespace
}  // namespace proofline::ffsm
