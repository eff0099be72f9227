// The published arms of tests/arms (UR5e, iiwa 14, Gen3, xArm7, each on a free-flying
// base) against MuJoCo's own routines at random postures and base poses:
//   J      vs mj_jacSite (hinge columns, LOCAL_WORLD_ALIGNED),
//   Jv_bar vs mj_jacSubtreeCom of the base,
//   H      vs mj_fullM (after mj_crb), in ffsm's ν ordering (dynamics.h),
//   J*     vs J_m − J_b H_b⁻¹ H_bm built from mj_fullM and mj_jacSite,
// and σ_min of J, J⊕, Γ and J* against the same matrices assembled from MuJoCo's
// quantities by the formulas of docs/design.md §3 (≤ 1e-9 relative).
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <string>

#include "src/ffsm/conditioning.h"
#include "src/ffsm/dynamics.h"
#include "src/ffsm/free_flyer.h"
#include "src/ffsm/kinematics.h"
#include "tests/ffsm/mujoco_reference.h"

namespace proofline::ffsm {
namespace {

using testing::arm_path;
using testing::mujoco_matrices;
using testing::MujocoMatrices;
using testing::MujocoReference;
using testing::RandomConfigurations;
using testing::smallest_singular_value;

struct Arm {
  const char* file;
  int joints;
};

const Arm kArms[] = {{"ur5e_free_flyer.xml", 6},
                     {"iiwa14_free_flyer.xml", 7},
                     {"gen3_free_flyer.xml", 7},
                     {"xarm7_free_flyer.xml", 7}};

class ArmsTest : public ::testing::TestWithParam<Arm> {};

TEST_P(ArmsTest, LoadsWithThePublishedChainLength) {
  MujocoReference ref(arm_path(GetParam().file), "cam");
  EXPECT_EQ(ref.model().joints(), GetParam().joints);
  EXPECT_EQ(ref.mj_model().nv, 6 + GetParam().joints);
}

TEST_P(ArmsTest, JacobiansAndInertiaMatchMujoco) {
  MujocoReference ref(arm_path(GetParam().file), "cam");
  const Model& model = ref.model();
  const int n = model.joints();
  RandomConfigurations random(7);
  Data data;
  for (int trial = 0; trial < 20; ++trial) {
    const Pose base = random.base_pose();
    const JointVector q = random.joints(n);
    ref.set_state(base, q);
    forward_kinematics(model, data, base, q);
    center_of_mass(model, data);
    com_jacobian(model, data);

    const ArmJacobian ours = frame_jacobian(model, data, ReferenceFrame::LOCAL_WORLD_ALIGNED);
    const ArmJacobian theirs = ref.site_jacobian_world_aligned();
    EXPECT_LT((ours - theirs).cwiseAbs().maxCoeff(), 1e-12) << trial;

    const ComJacobian jv_bar_theirs = base.rotation.transpose() * ref.com_jacobian_world();
    EXPECT_LT((data.Jv_bar - jv_bar_theirs).cwiseAbs().maxCoeff(), 1e-12) << trial;
    EXPECT_LT((data.com - ref.subtree_com()).norm(), 1e-12) << trial;

    // ν = T⁻¹ qvel with T = blockdiag(R_tb, I₃, I_n): H_ours = Tᵀ H_mujoco T.
    const MassMatrix h_mujoco = ref.mass_matrix_mujoco_order();
    Eigen::MatrixXd t = Eigen::MatrixXd::Identity(6 + n, 6 + n);
    t.topLeftCorner<3, 3>() = base.rotation;
    const Eigen::MatrixXd expected = t.transpose() * h_mujoco * t;
    const MassMatrix& h = mass_matrix(model, data);
    EXPECT_LT((h - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.cwiseAbs().maxCoeff())
        << trial;

    const ArmJacobian j_star = generalized_jacobian(model, data);
    const ArmJacobian j_star_theirs = ref.generalized_jacobian_mujoco();
    EXPECT_LT((j_star - j_star_theirs).cwiseAbs().maxCoeff(), 1e-10) << trial;
  }
}

TEST_P(ArmsTest, SigmaMinMatchesMujocoToOnePartInABillion) {
  MujocoReference ref(arm_path(GetParam().file), "cam");
  const Model& model = ref.model();
  const int n = model.joints();
  RandomConfigurations random(11);
  Data data;
  for (int trial = 0; trial < 20; ++trial) {
    const Pose base = random.base_pose();
    const JointVector q = random.joints(n);
    ref.set_state(base, q);
    const MujocoMatrices theirs = mujoco_matrices(ref, base);
    const double j = smallest_singular_value(theirs.J);
    const double j_plus = smallest_singular_value(theirs.J_plus);
    const double g = smallest_singular_value(theirs.gamma);
    const double j_star = smallest_singular_value(ref.generalized_jacobian_mujoco());

    const Conditioning c = evaluate_conditioning(model, data, base, q);
    EXPECT_NEAR(c.sigma_min_J, j, 1e-9 * j) << trial;
    EXPECT_NEAR(c.sigma_min_J_plus, j_plus, 1e-9 * j_plus) << trial;
    EXPECT_NEAR(c.sigma_min_gamma, g, 1e-9 * g) << trial;
    EXPECT_NEAR(c.sigma_min_J_star, j_star, 1e-9 * j_star) << trial;
    EXPECT_EQ(c.sigma_J.size(), std::min(6, n));
    EXPECT_EQ(c.sigma_gamma.size(), std::min(12, 6 + n));
    EXPECT_EQ(c.det_J.has_value(), n == 6);
    // Yoshikawa: √det(J Jᵀ) of MuJoCo's J.
    const double manipulability = std::sqrt((theirs.J * theirs.J.transpose()).determinant());
    EXPECT_NEAR(c.manipulability, manipulability, 1e-9 * manipulability) << trial;

    const SigmaMinima fast = evaluate_sigma_min_with_star(model, data, base, q);
    EXPECT_NEAR(fast.J, j, 1e-9 * j) << trial;
    EXPECT_NEAR(fast.J_plus, j_plus, 1e-9 * j_plus) << trial;
    EXPECT_NEAR(fast.gamma, g, 1e-9 * g) << trial;
    EXPECT_NEAR(fast.J_star, j_star, 1e-9 * j_star) << trial;
  }
}

TEST_P(ArmsTest, WrongJointCountIsRefusedWithTheExpectedCount) {
  MujocoReference ref(arm_path(GetParam().file), "cam");
  Data data;
  const int n = ref.model().joints();
  try {
    forward_kinematics(ref.model(), data, Pose::identity(), JointVector::Zero(n + 1));
    FAIL() << "accepted " << n + 1 << " joint angles";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("expected " + std::to_string(n)), std::string::npos)
        << error.what();
  }
}

INSTANTIATE_TEST_SUITE_P(PublishedArms, ArmsTest, ::testing::ValuesIn(kArms),
                         [](const ::testing::TestParamInfo<Arm>& info) {
                           std::string name = info.param.file;
                           return name.substr(0, name.find('_'));
                         });

}  // namespace
}  // namespace proofline::ffsm
