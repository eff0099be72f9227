#include "src/ffsm/ur_ik.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <random>

#include "src/common/angles.h"
#include "src/ffsm/mjcf_loader.h"

namespace proofline::ffsm {
namespace {

// The default model's table as docs/design.md §3 states it (UR3 with A2, A3 × 1.18).
UrDhParameters design_dh() {
  return {0.1519, -0.24365 * 1.18, -0.21325 * 1.18, 0.11235, 0.08535, 0.0819};
}

JointVector random_q(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  JointVector q(6);
  for (int j = 0; j < 6; ++j) q[j] = angle(rng);
  return q;
}

double pose_error(const Pose& a, const Pose& b) {
  return std::max((a.translation - b.translation).cwiseAbs().maxCoeff(),
                  (a.rotation - b.rotation).cwiseAbs().maxCoeff());
}

double angle_distance(const JointVector& a, const JointVector& b) {
  double worst = 0.0;
  for (int j = 0; j < 6; ++j) worst = std::max(worst, std::abs(wrap_angle(a[j] - b[j])));
  return worst;
}

TEST(UrIk, EveryValidBranchReproducesThePoseByForwardKinematics) {
  std::mt19937_64 rng(1);
  const UrDhParameters dh = design_dh();
  int valid = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Pose target = ur_forward(dh, random_q(rng));
    for (const UrIkSolution& s : ur_inverse(dh, target)) {
      if (!s.valid) continue;
      ++valid;
      ASSERT_LE(pose_error(ur_forward(dh, s.q), target), 1e-10) << s.branch.name();
    }
  }
  EXPECT_GE(valid, 1000);
}

TEST(UrIk, GeneratingConfigurationIsRecoveredOnItsOwnBranch) {
  std::mt19937_64 rng(2);
  const UrDhParameters dh = design_dh();
  for (int trial = 0; trial < 1000; ++trial) {
    const JointVector q = random_q(rng);
    const UrBranch branch = ur_branch_of(dh, q);
    const UrIkSolution s = ur_inverse(dh, ur_forward(dh, q))[branch.index()];
    ASSERT_TRUE(s.valid) << s.reason;
    EXPECT_LE(angle_distance(s.q, q), 1e-6) << branch.name();
  }
}

TEST(UrIk, GenericPoseHasEightDistinctBranchesEachLabelledAsRequested) {
  const UrDhParameters dh = design_dh();
  JointVector q(6);
  q << 0.3, -1.1, 1.2, -0.7, 1.0, 0.4;
  const auto solutions = ur_inverse(dh, ur_forward(dh, q));
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(solutions[i].valid) << solutions[i].branch.name() << ": " << solutions[i].reason;
    EXPECT_EQ(ur_branch_of(dh, solutions[i].q), solutions[i].branch);
    for (int j = 0; j < i; ++j) EXPECT_GT(angle_distance(solutions[i].q, solutions[j].q), 1e-3);
  }
}

TEST(UrIk, PoseBeyondReachGivesReasonsAndNoAngles) {
  Pose far;
  far.translation << 3.0, 0.0, 0.5;
  for (const UrIkSolution& s : ur_inverse(design_dh(), far)) {
    EXPECT_FALSE(s.valid);
    EXPECT_NE(s.reason.find("unreachable"), std::string::npos) << s.reason;
    EXPECT_TRUE(s.q.allFinite());
  }
}

TEST(UrIk, WristCentreOnTheBaseAxisIsRefusedNamingD4) {
  const UrDhParameters dh = design_dh();
  Pose target;  // tool axis +z, wrist centre on the base axis
  target.translation << 0.0, 0.0, 0.4 + dh.d6;
  for (const UrIkSolution& s : ur_inverse(dh, target)) {
    EXPECT_FALSE(s.valid);
    EXPECT_NE(s.reason.find("d4"), std::string::npos) << s.reason;
  }
}

TEST(UrIk, NonFinitePoseIsRefused) {
  Pose target;
  target.translation << NAN, 0.0, 0.0;
  for (const UrIkSolution& s : ur_inverse(design_dh(), target)) EXPECT_FALSE(s.valid);
}

TEST(UrIk, NearestSolutionFollowsTheReference) {
  const UrDhParameters dh = design_dh();
  JointVector q(6);
  q << -0.4, -1.6, 0.9, 0.2, -1.3, 2.0;
  const auto solutions = ur_inverse(dh, ur_forward(dh, q));
  JointVector nudged = q;
  nudged.array() += 0.05;
  const int best = nearest_solution(solutions, nudged);
  ASSERT_GE(best, 0);
  EXPECT_LE(angle_distance(solutions[best].q, q), 1e-8);
}

TEST(UrGeometry, DefaultModelYieldsTheDesignTable) {
  const UrGeometryRecovery recovery = ur_geometry_from_model(load_default_model());
  ASSERT_TRUE(recovery.ok) << recovery.reason;
  const UrDhParameters expected = design_dh();
  EXPECT_NEAR(recovery.geometry.dh.d1, expected.d1, 1e-12);
  EXPECT_NEAR(recovery.geometry.dh.a2, expected.a2, 1e-12);
  EXPECT_NEAR(recovery.geometry.dh.a3, expected.a3, 1e-12);
  EXPECT_NEAR(recovery.geometry.dh.d4, expected.d4, 1e-12);
  EXPECT_NEAR(recovery.geometry.dh.d5, expected.d5, 1e-12);
  EXPECT_NEAR(recovery.geometry.dh.d6, expected.d6, 1e-12);
  EXPECT_NEAR(recovery.geometry.mount.translation.z(), 0.15, 1e-12);
}

// MuJoCo's own kinematics of the default MJCF, base at the world origin.
Pose mujoco_site_pose(const mjModel& m, mjData& d, const JointVector& q) {
  mj_resetData(&m, &d);
  for (int j = 0; j < 6; ++j) d.qpos[7 + j] = q[j];
  mj_kinematics(&m, &d);
  const int site = mj_name2id(&m, mjOBJ_SITE, "cam");
  Pose pose;
  for (int r = 0; r < 3; ++r) {
    pose.translation[r] = d.site_xpos[3 * site + r];
    for (int c = 0; c < 3; ++c) pose.rotation(r, c) = d.site_xmat[9 * site + 3 * r + c];
  }
  return pose;
}

TEST(UrGeometry, ClosedFormSolutionsReachTheCameraPoseInMujoco) {
  MjModelPtr mj = compile_default_mjcf();
  MjDataPtr data(mj_makeData(mj.get()));
  const UrGeometryRecovery recovery = ur_geometry_from_model(load_default_model());
  ASSERT_TRUE(recovery.ok) << recovery.reason;
  std::mt19937_64 rng(3);
  int valid = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Pose target = mujoco_site_pose(*mj, *data, random_q(rng));
    for (const UrIkSolution& s : ur_inverse(recovery.geometry, target)) {
      if (!s.valid) continue;
      ++valid;
      EXPECT_LE(pose_error(mujoco_site_pose(*mj, *data, s.q), target), 1e-10) << s.branch.name();
    }
  }
  EXPECT_GE(valid, 50);  // every target came from a posture, so each has a solution
}

TEST(UrGeometry, WrongTwistIsRefusedWithTheEntryNamed) {
  Model model = load_default_model();
  model.joint_placement[4].rotation = axis_angle_rotation(Vector3::UnitX(), -kPi / 2);
  const UrGeometryRecovery recovery = ur_geometry_from_model(model);
  EXPECT_FALSE(recovery.ok);
  EXPECT_NE(recovery.reason.find("not a UR-family arm"), std::string::npos) << recovery.reason;
  EXPECT_NE(recovery.reason.find("α4"), std::string::npos) << recovery.reason;
}

TEST(UrGeometry, ElbowOffsetIsRefusedWithTheEntryNamed) {
  Model model = load_default_model();
  model.joint_placement[3].translation.z() = 0.03;  // d3 ≠ 0
  const UrGeometryRecovery recovery = ur_geometry_from_model(model);
  EXPECT_FALSE(recovery.ok);
  EXPECT_NE(recovery.reason.find("d3"), std::string::npos) << recovery.reason;
}

TEST(UrGeometry, TiltedJointAxisIsRefused) {
  Model model = load_default_model();
  model.joint_axis[1] = Vector3(0.0, 0.1, 1.0).normalized();
  const UrGeometryRecovery recovery = ur_geometry_from_model(model);
  EXPECT_FALSE(recovery.ok);
  EXPECT_NE(recovery.reason.find("not a UR-family arm"), std::string::npos) << recovery.reason;
}

}  // namespace
}  // namespace proofline::ffsm
