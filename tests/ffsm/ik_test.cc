#include "src/ffsm/ik.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "src/common/angles.h"
#include "src/ffsm/kinematics.h"
#include "src/ffsm/mjcf_loader.h"
#include "src/ffsm/ur_ik.h"

namespace proofline::ffsm {
namespace {

JointVector random_q(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  JointVector q(6);
  for (int j = 0; j < 6; ++j) q[j] = angle(rng);
  return q;
}

double pose_difference(const Pose& a, const Pose& b) {
  return std::max((a.translation - b.translation).cwiseAbs().maxCoeff(),
                  (a.rotation - b.rotation).cwiseAbs().maxCoeff());
}

double angle_distance(const JointVector& a, const JointVector& b) {
  double worst = 0.0;
  for (int j = 0; j < 6; ++j) worst = std::max(worst, std::abs(wrap_angle(a[j] - b[j])));
  return worst;
}

Pose camera_pose(const Model& model, Data& data, const JointVector& q) {
  forward_kinematics(model, data, Pose::identity(), q);
  return data.frame_pose;
}

class IkOnDefaultModel : public ::testing::Test {
 protected:
  void SetUp() override {
    const UrGeometryRecovery recovery = ur_geometry_from_model(model_);
    ASSERT_TRUE(recovery.ok) << recovery.reason;
    geometry_ = recovery.geometry;
  }
  Model model_ = load_default_model();
  UrGeometry geometry_;
  Data data_;
};

TEST_F(IkOnDefaultModel, ClosedFormRoundTripReachesThousandRandomReachablePoses) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 1000; ++trial) {
    const Pose target = camera_pose(model_, data_, random_q(rng));
    int valid = 0;
    for (const UrIkSolution& s : ur_inverse(geometry_, target)) {
      if (!s.valid) continue;
      ++valid;
      ASSERT_LE(pose_difference(camera_pose(model_, data_, s.q), target), 1e-10) << s.branch.name();
    }
    ASSERT_GE(valid, 1) << "trial " << trial;
  }
}

TEST_F(IkOnDefaultModel, NumericalRoundTripReachesThousandRandomReachablePoses) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (int trial = 0; trial < 1000; ++trial) {
    const JointVector q = random_q(rng);
    const Pose target = camera_pose(model_, data_, q);
    JointVector seed = q;
    for (int j = 0; j < 6; ++j) seed[j] += noise(rng);
    const IkSummary summary = solve_ik(model_, data_, target, seed);
    ASSERT_TRUE(summary.converged) << summary.brief_report();
    ASSERT_LE(pose_difference(camera_pose(model_, data_, summary.q), target), 1e-10);
  }
}

TEST_F(IkOnDefaultModel, BothSolversAgreeOnTheRequestedBranch) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> noise(0.0, 0.05);
  int compared = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Pose target = camera_pose(model_, data_, random_q(rng));
    const auto solutions = ur_inverse(geometry_, target);
    for (const UrIkSolution& s : solutions) {
      if (!s.valid) continue;
      // Near a singularity two branches meet and "which branch" has no answer.
      double separation = kPi;
      for (const UrIkSolution& other : solutions) {
        if (other.valid && other.branch != s.branch) {
          separation = std::min(separation, angle_distance(other.q, s.q));
        }
      }
      if (separation < 0.5) continue;
      JointVector seed = s.q;
      for (int j = 0; j < 6; ++j) seed[j] += noise(rng);
      const IkSummary summary = solve_ik(model_, data_, target, seed);
      ASSERT_TRUE(summary.converged) << summary.brief_report();
      EXPECT_EQ(ur_branch_of(geometry_.dh, summary.q), s.branch);
      EXPECT_LE(angle_distance(summary.q, s.q), 1e-7) << s.branch.name();
      ++compared;
    }
  }
  EXPECT_GE(compared, 400);
}

TEST_F(IkOnDefaultModel, UnreachablePoseEndsWithAReasonNotACrash) {
  Pose far;
  far.translation << 2.5, 0.0, 0.3;
  const IkSummary summary = solve_ik(model_, data_, far, JointVector::Zero(6));
  EXPECT_FALSE(summary.converged);
  EXPECT_EQ(summary.termination, IkTermination::kNoProgress);
  EXPECT_NE(summary.reason.find("out of reach"), std::string::npos) << summary.reason;
  EXPECT_TRUE(summary.q.allFinite());
  EXPECT_GT(summary.residual, 1.0);
}

TEST_F(IkOnDefaultModel, NonFiniteTargetIsReportedAsInvalidInput) {
  Pose target;
  target.translation.x() = NAN;
  const IkSummary summary = solve_ik(model_, data_, target, JointVector::Zero(6));
  EXPECT_FALSE(summary.converged);
  EXPECT_EQ(summary.termination, IkTermination::kInvalidInput);
}

TEST(PoseError, IsZeroAtTheTargetAndFirstOrderInTheJacobian) {
  // e(q + δ) ≈ −J·δ... checked against a finite difference of FK through the LOCAL Jacobian.
  const Model model = load_default_model();
  Data data;
  JointVector q(6);
  q << 0.2, -0.9, 0.7, -0.4, 1.1, 0.3;
  const Pose target = camera_pose(model, data, q);
  EXPECT_LE(pose_error(target, target).norm(), 1e-15);
  forward_kinematics(model, data, Pose::identity(), q);
  const ArmJacobian jacobian = frame_jacobian(model, data, ReferenceFrame::LOCAL);
  JointVector delta(6);
  delta << 1e-6, -2e-6, 1.5e-6, 0.5e-6, -1e-6, 2e-6;
  const Pose moved = camera_pose(model, data, q + delta);
  // Seen from the unmoved pose, the moved target is J·δ away.
  EXPECT_LE((pose_error(target, moved) - jacobian * delta).norm(), 1e-10);
}

}  // namespace
}  // namespace proofline::ffsm
