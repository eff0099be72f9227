// Our forward kinematics, frame Jacobians, centre of mass and mass matrix against
// MuJoCo's own routines on the same compiled model, at random configurations and
// random base poses, for three models written in different MJCF styles.
#include "src/ffsm/kinematics.h"

#include <gtest/gtest.h>

#include <memory>

#include "src/ffsm/dynamics.h"
#include "tests/ffsm/mujoco_reference.h"

namespace proofline::ffsm {
namespace {

using testing::MujocoReference;
using testing::RandomConfigurations;

constexpr int kSamples = 40;
constexpr double kTolerance = 1e-12;

struct ModelCase {
  const char* label;
  std::string path;
  const char* frame;
};

std::vector<ModelCase> model_cases() {
  return {{"default", testing::default_model_path(), "cam"},
          {"styled_defaults", testing::testdata("styled_defaults.xml"), "cam"},
          {"dh_site_named", testing::testdata("dh_site_named.xml"), "tool_camera"}};
}

class AgainstMujoco : public ::testing::TestWithParam<ModelCase> {
 protected:
  void SetUp() override {
    reference_ = std::make_unique<MujocoReference>(GetParam().path, GetParam().frame);
  }
  // Runs both sides on one random configuration.
  void next_configuration() {
    base_ = random_.base_pose();
    q_ = random_.joints();
    reference_->set_state(base_, q_);
    forward_kinematics(model(), data_, base_, q_);
    center_of_mass(model(), data_);
  }
  const Model& model() const { return reference_->model(); }

  std::unique_ptr<MujocoReference> reference_;
  RandomConfigurations random_{20261213};
  Data data_;
  Pose base_;
  JointVector q_;
};

TEST_P(AgainstMujoco, FramePoseEqualsSitePose) {
  for (int s = 0; s < kSamples; ++s) {
    next_configuration();
    const Pose site = reference_->site_pose();
    EXPECT_LT((data_.frame_pose.translation - site.translation).norm(), kTolerance);
    EXPECT_LT((data_.frame_pose.rotation - site.rotation).cwiseAbs().maxCoeff(), kTolerance);
  }
}

TEST_P(AgainstMujoco, LocalWorldAlignedJacobianEqualsJacSite) {
  for (int s = 0; s < kSamples; ++s) {
    next_configuration();
    const ArmJacobian ours = frame_jacobian(model(), data_, ReferenceFrame::LOCAL_WORLD_ALIGNED);
    const ArmJacobian theirs = reference_->site_jacobian_world_aligned();
    EXPECT_LT((ours - theirs).cwiseAbs().maxCoeff(), kTolerance) << "sample " << s;
  }
}

TEST_P(AgainstMujoco, LocalJacobianIsJacSiteInSiteAxes) {
  for (int s = 0; s < kSamples; ++s) {
    next_configuration();
    const ArmJacobian ours = frame_jacobian(model(), data_, ReferenceFrame::LOCAL);
    const ArmJacobian world = reference_->site_jacobian_world_aligned();
    const Matrix3 r_et = reference_->site_pose().rotation.transpose();
    ArmJacobian theirs(6, 6);
    theirs.topRows<3>() = r_et * world.topRows<3>();
    theirs.bottomRows<3>() = r_et * world.bottomRows<3>();
    EXPECT_LT((ours - theirs).cwiseAbs().maxCoeff(), kTolerance) << "sample " << s;
  }
}

TEST_P(AgainstMujoco, WorldJacobianIsVelocityOfThePointAtTheWorldOrigin) {
  for (int s = 0; s < kSamples; ++s) {
    next_configuration();
    const ArmJacobian ours = frame_jacobian(model(), data_, ReferenceFrame::WORLD);
    ArmJacobian theirs = reference_->site_jacobian_world_aligned();
    const Vector3 p_te = reference_->site_pose().translation;
    for (int j = 0; j < 6; ++j) {
      // v(0) = v(p) + ω × (0 − p)
      theirs.col(j).head<3>() += Vector3(theirs.col(j).tail<3>()).cross(-p_te);
    }
    EXPECT_LT((ours - theirs).cwiseAbs().maxCoeff(), kTolerance) << "sample " << s;
  }
}

TEST_P(AgainstMujoco, CenterOfMassEqualsSubtreeCom) {
  for (int s = 0; s < kSamples; ++s) {
    next_configuration();
    EXPECT_LT((data_.com - reference_->subtree_com()).norm(), kTolerance);
  }
}

TEST_P(AgainstMujoco, TotalMassEqualsBaseSubtreeMass) {
  const mjModel& m = reference_->mj_model();
  const int base = mj_name2id(&m, mjOBJ_BODY, model().base_name.c_str());
  EXPECT_NEAR(model().total_mass(), m.body_subtreemass[base], 1e-12);
}

TEST_P(AgainstMujoco, ComJacobianEqualsJacSubtreeComInBaseAxes) {
  for (int s = 0; s < kSamples; ++s) {
    next_configuration();
    com_jacobian(model(), data_);
    const ComJacobian theirs = base_.rotation.transpose() * reference_->com_jacobian_world();
    EXPECT_LT((data_.Jv_bar - theirs).cwiseAbs().maxCoeff(), kTolerance) << "sample " << s;
  }
}

TEST_P(AgainstMujoco, MassMatrixEqualsFullMInLocalFreeFlyerConvention) {
  for (int s = 0; s < kSamples; ++s) {
    next_configuration();
    const MassMatrix ours = mass_matrix(model(), data_);
    const MassMatrix mujoco = reference_->mass_matrix_mujoco_order();
    // qvel_mujoco = T ν, T = blockdiag(R_tb, I, I)  ⇒  M_ours = Tᵀ M_mujoco T.
    MassMatrix t = MassMatrix::Identity(12, 12);
    t.topLeftCorner<3, 3>() = base_.rotation;
    const MassMatrix theirs = t.transpose() * mujoco * t;
    const double scale = std::max(1.0, theirs.cwiseAbs().maxCoeff());
    EXPECT_LT((ours - theirs).cwiseAbs().maxCoeff(), 1e-12 * scale) << "sample " << s;
  }
}

TEST_P(AgainstMujoco, MassMatrixCouplingIsTotalMassTimesComJacobian) {
  for (int s = 0; s < kSamples; ++s) {
    next_configuration();
    com_jacobian(model(), data_);
    const MassMatrix& m = mass_matrix(model(), data_);
    const ComJacobian from_m = m.block<3, 6>(0, 6) / data_.total_mass;
    EXPECT_LT((from_m - data_.Jv_bar).cwiseAbs().maxCoeff(), kTolerance);
  }
}

TEST_P(AgainstMujoco, ForwardKinematicsFiniteDifferencesAgreeWithJacobian) {
  constexpr double kStep = 1e-6;
  for (int s = 0; s < 10; ++s) {
    next_configuration();
    const ArmJacobian jacobian =
        frame_jacobian(model(), data_, ReferenceFrame::LOCAL_WORLD_ALIGNED);
    Data plus, minus;
    for (int j = 0; j < 6; ++j) {
      JointVector qp = q_, qm = q_;
      qp[j] += kStep;
      qm[j] -= kStep;
      forward_kinematics(model(), plus, base_, qp);
      forward_kinematics(model(), minus, base_, qm);
      const Vector3 v =
          (plus.frame_pose.translation - minus.frame_pose.translation) / (2.0 * kStep);
      const Eigen::AngleAxisd turn(plus.frame_pose.rotation *
                                   minus.frame_pose.rotation.transpose());
      const Vector3 w = turn.axis() * turn.angle() / (2.0 * kStep);
      EXPECT_LT((v - jacobian.col(j).head<3>()).norm(), 1e-8) << "joint " << j;
      EXPECT_LT((w - jacobian.col(j).tail<3>()).norm(), 1e-8) << "joint " << j;
    }
  }
}

TEST_P(AgainstMujoco, BaseJacobianEqualsJacSiteFreeColumnsInLocalConvention) {
  for (int s = 0; s < kSamples; ++s) {
    next_configuration();
    const Matrix6 ours = frame_base_jacobian(model(), data_, ReferenceFrame::LOCAL_WORLD_ALIGNED);
    const mjModel& m = reference_->mj_model();
    std::vector<mjtNum> jacp(3 * m.nv), jacr(3 * m.nv);
    const int site = mj_name2id(&m, mjOBJ_SITE, GetParam().frame);
    mj_jacSite(&m, &reference_->mj_data(), jacp.data(), jacr.data(), site);
    const int base = mj_name2id(&m, mjOBJ_BODY, model().base_name.c_str());
    const int dof = m.jnt_dofadr[m.body_jntadr[base]];
    Matrix6 mujoco;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 6; ++c) {
        mujoco(r, c) = jacp[r * m.nv + dof + c];
        mujoco(3 + r, c) = jacr[r * m.nv + dof + c];
      }
    }
    Matrix6 t = Matrix6::Identity();  // qvel_mujoco = T ν
    t.topLeftCorner<3, 3>() = base_.rotation;
    EXPECT_LT((ours - mujoco * t).cwiseAbs().maxCoeff(), kTolerance) << "sample " << s;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, AgainstMujoco, ::testing::ValuesIn(model_cases()),
                         [](const ::testing::TestParamInfo<ModelCase>& info) {
                           return std::string(info.param.label);
                         });

}  // namespace
}  // namespace proofline::ffsm
