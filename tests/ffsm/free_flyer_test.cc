// J⊕, Γ, Γ⁻¹ and J*: identities that hold by construction, checked numerically, and
// J* against the same formula assembled from MuJoCo's matrices.
#include "src/ffsm/free_flyer.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "src/ffsm/conditioning.h"
#include "src/ffsm/dynamics.h"
#include "src/ffsm/kinematics.h"
#include "tests/ffsm/mujoco_reference.h"

namespace proofline::ffsm {
namespace {

using testing::MujocoReference;
using testing::RandomConfigurations;

class FreeFlyer : public ::testing::Test {
 protected:
  void evaluate(const Pose& base, const JointVector& q) {
    forward_kinematics(model_, data_, base, q);
    center_of_mass(model_, data_);
    com_jacobian(model_, data_);
    circumcentroidal_jacobian(model_, data_);
    gamma(model_, data_);
  }
  Model model_ = load_default_model();
  Data data_;
  RandomConfigurations random_{7};
};

TEST_F(FreeFlyer, GammaTimesClosedFormInverseIsIdentityAwayFromSingularities) {
  int checked = 0;
  for (int s = 0; s < 50; ++s) {
    evaluate(random_.base_pose(), random_.joints());
    // Away from singularities: skip the rare random configuration near one.
    if (Eigen::JacobiSVD<Matrix6>(data_.J_plus).singularValues()(5) < 1e-3) continue;
    ASSERT_TRUE(gamma_inverse(model_, data_));
    const Matrix12 product = data_.gamma * data_.gamma_inv;
    EXPECT_LT((product - Matrix12::Identity()).cwiseAbs().maxCoeff(), 1e-10);
    const Matrix12 other = data_.gamma_inv * data_.gamma;
    EXPECT_LT((other - Matrix12::Identity()).cwiseAbs().maxCoeff(), 1e-10);
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

TEST_F(FreeFlyer, GammaInverseReportsFailureAtTheNeutralConfiguration) {
  evaluate(Pose::identity(), JointVector::Zero(6));
  EXPECT_FALSE(gamma_inverse(model_, data_));
}

TEST_F(FreeFlyer, CircumcentroidalRotationRowsEqualTheArmJacobians) {
  for (int s = 0; s < 20; ++s) {
    evaluate(random_.base_pose(), random_.joints());
    EXPECT_EQ(data_.J_plus.bottomRows<3>(), data_.J.bottomRows<3>());
  }
}

TEST_F(FreeFlyer, CircumcentroidalTranslationRowsAreCameraVelocityRelativeToCom) {
  // Independent route: finite differences of p_ec-free quantity R_teᵀ(p_te − p_tc)'s
  // rate seen with the camera axes frozen: J⊕_v = R_teᵀ (∂p_te/∂q − ∂p_tc/∂q).
  constexpr double kStep = 1e-6;
  const Pose base = random_.base_pose();
  const JointVector q = random_.joints();
  evaluate(base, q);
  const Matrix3 r_et = data_.frame_pose.rotation.transpose();
  const ArmJacobian j_plus = data_.J_plus;
  Data plus, minus;
  for (int j = 0; j < 6; ++j) {
    JointVector qp = q, qm = q;
    qp[j] += kStep;
    qm[j] -= kStep;
    forward_kinematics(model_, plus, base, qp);
    forward_kinematics(model_, minus, base, qm);
    const Vector3 d_camera = (plus.frame_pose.translation - minus.frame_pose.translation);
    const Vector3 d_com = center_of_mass(model_, plus) - center_of_mass(model_, minus);
    const Vector3 expected = r_et * (d_camera - d_com) / (2.0 * kStep);
    EXPECT_LT((expected - j_plus.col(j).head<3>()).norm(), 1e-8) << "joint " << j;
  }
}

TEST_F(FreeFlyer, GammaMapsGeneralizedVelocityToComVelocity) {
  // Rows 0..2 of Γ ν are the world CoM velocity: check by finite differences of the
  // CoM along the motion ν (base twist in base axes, then joint rates).
  constexpr double kStep = 1e-6;
  const Pose base = random_.base_pose();
  const JointVector q = random_.joints();
  evaluate(base, q);
  Eigen::Matrix<double, 12, 1> nu;
  nu << 0.3, -0.2, 0.5, 0.1, 0.4, -0.3, 0.2, -0.1, 0.3, 0.5, -0.4, 0.2;
  const Vector3 v_c = (data_.gamma * nu).head<3>();
  auto com_after = [&](double t) {
    Pose moved = base;
    moved.translation += base.rotation * nu.head<3>() * t;
    moved.rotation = base.rotation * axis_angle_rotation(nu.segment<3>(3).normalized(),
                                                         nu.segment<3>(3).norm() * t);
    Data d;
    forward_kinematics(model_, d, moved, q + nu.tail<6>() * t);
    return center_of_mass(model_, d);
  };
  const Vector3 expected = (com_after(kStep) - com_after(-kStep)) / (2.0 * kStep);
  EXPECT_LT((expected - v_c).norm(), 1e-8);
}

TEST_F(FreeFlyer, GeneralizedJacobianEqualsTheFormulaOnMujocoMatrices) {
  MujocoReference reference(testing::default_model_path(), "cam");
  const Model& model = reference.model();
  for (int s = 0; s < 10; ++s) {
    const Pose base = random_.base_pose();
    const JointVector q = random_.joints();
    reference.set_state(base, q);
    forward_kinematics(model, data_, base, q);
    mass_matrix(model, data_);
    const ArmJacobian ours = generalized_jacobian(model, data_);

    const ArmJacobian theirs = reference.generalized_jacobian_mujoco();
    EXPECT_LT((ours - theirs).cwiseAbs().maxCoeff(), 1e-11) << "sample " << s;
  }
}

TEST_F(FreeFlyer, HeavyBaseMakesGeneralizedJacobianTendToTheFixedBaseJacobian) {
  const Pose base = Pose::identity();
  const JointVector q = random_.joints();
  forward_kinematics(model_, data_, base, q);
  mass_matrix(model_, data_);
  const ArmJacobian light_base = generalized_jacobian(model_, data_);
  Model heavy = model_;
  heavy.base.mass *= 100.0;
  heavy.base.inertia *= 100.0;
  Data heavy_data;
  forward_kinematics(heavy, heavy_data, base, q);
  mass_matrix(heavy, heavy_data);
  const ArmJacobian heavy_base = generalized_jacobian(heavy, heavy_data);
  // A heavy base barely moves: J* tends to the fixed-base J.
  const ArmJacobian fixed = frame_jacobian(model_, data_, ReferenceFrame::LOCAL);
  EXPECT_LT((heavy_base - fixed).norm(), (light_base - fixed).norm());
  EXPECT_GT((light_base - heavy_base).norm(), 1e-3);
}

}  // namespace
}  // namespace proofline::ffsm
