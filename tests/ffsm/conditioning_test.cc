// The fast σ_min method (inverse + largest Gram eigenvalue) against a plain
// Eigen::JacobiSVD, and evaluate_conditioning's fields against their definitions.
#include "src/ffsm/conditioning.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "src/ffsm/free_flyer.h"
#include "src/ffsm/kinematics.h"
#include "src/ffsm/scaling.h"
#include "tests/ffsm/mujoco_reference.h"

namespace proofline::ffsm {
namespace {

using testing::RandomConfigurations;

class ConditioningTest : public ::testing::Test {
 protected:
  Model model_ = load_default_model();
  Data data_;
  RandomConfigurations random_{31};
};

double jacobi_sigma_min(const Matrix12& a) {
  return Eigen::JacobiSVD<Matrix12>(a).singularValues()(11);
}
double jacobi_sigma_min(const Matrix6& a) {
  return Eigen::JacobiSVD<Matrix6>(a).singularValues()(5);
}

TEST_F(ConditioningTest, FastSigmaMinEqualsJacobiSvdAtRandomConfigurations) {
  for (int s = 0; s < 100; ++s) {
    const Pose base = random_.base_pose();
    const JointVector q = random_.joints();
    const SigmaMinima fast = evaluate_sigma_min(model_, data_, base, q);
    gamma(model_, data_);
    const double j = jacobi_sigma_min(Matrix6(data_.J));
    const double j_plus = jacobi_sigma_min(Matrix6(data_.J_plus));
    const double g = jacobi_sigma_min(Matrix12(data_.gamma));
    EXPECT_NEAR(fast.J, j, 1e-13 + 1e-10 * j) << "sample " << s;
    EXPECT_NEAR(fast.J_plus, j_plus, 1e-13 + 1e-10 * j_plus) << "sample " << s;
    EXPECT_NEAR(fast.gamma, g, 1e-13 + 1e-10 * g) << "sample " << s;
  }
}

TEST_F(ConditioningTest, FastSigmaMinEqualsJacobiSvdOnTheScaledModelCaseThatOnceDisagreed) {
  // rebuild-cubic's fixed-standoff leg met this configuration of the α = 1.18 linear
  // model, where an earlier λ_max iteration converged to an inner eigenvalue
  // (0.2512 instead of 0.1356 for σ_min(J)).
  const Model scaled = scale(model_, 1.18, MassLaw::kLinear);
  JointVector q(6);
  q << -5.34e-14, -1.57763989659616, 1.16981607958601, -1.34217618298988, 1.30000000000001,
      5.64e-14;
  const SigmaMinima fast = evaluate_sigma_min(scaled, data_, Pose::identity(), q);
  gamma(scaled, data_);
  const double j = jacobi_sigma_min(Matrix6(data_.J));
  const double j_plus = jacobi_sigma_min(Matrix6(data_.J_plus));
  const double g = jacobi_sigma_min(Matrix12(data_.gamma));
  EXPECT_NEAR(fast.J, j, 1e-10 * j);
  EXPECT_NEAR(fast.J_plus, j_plus, 1e-10 * j_plus);
  EXPECT_NEAR(fast.gamma, g, 1e-10 * g);
}

TEST_F(ConditioningTest, FastSigmaMinStaysAccurateApproachingTheElbowSingularity) {
  // σ_min ∝ |sin θ3|: walk θ3 down to 1e-9 rad; both methods must agree to ~ε·‖A‖.
  JointVector q(6);
  q << 0.4, -1.1, 0.0, -0.7, 1.2, 0.3;
  for (double theta3 = 1e-1; theta3 > 1e-9; theta3 /= 10.0) {
    q[2] = theta3;
    const SigmaMinima fast = evaluate_sigma_min(model_, data_, Pose::identity(), q);
    gamma(model_, data_);
    const double g = jacobi_sigma_min(Matrix12(data_.gamma));
    EXPECT_NEAR(fast.gamma, g, 1e-14 + 1e-8 * g) << "theta3 " << theta3;
    EXPECT_LT(fast.gamma, 10.0 * theta3);
  }
}

TEST_F(ConditioningTest, ConditioningSpectraMatchMujocosMatrices) {
  // The independent matrices: MuJoCo's mj_jacSite (rotated into the camera frame) and
  // mj_jacSubtreeCom; the spectra are checked through invariants that need no SVD:
  // Σσ² = ‖A‖_F², ∏σ = |det A|, and σ_max² = λ_max(AᵀA) by a self-adjoint eigen solve.
  testing::MujocoReference reference(testing::default_model_path(), "cam");
  for (int s = 0; s < 20; ++s) {
    const Pose base = random_.base_pose();
    const JointVector q = random_.joints();
    reference.set_state(base, q);
    const Matrix3 r_et = reference.site_pose().rotation.transpose();
    const ArmJacobian world = reference.site_jacobian_world_aligned();
    Matrix6 j;
    j.topRows<3>() = r_et * world.topRows<3>();
    j.bottomRows<3>() = r_et * world.bottomRows<3>();
    const Eigen::Matrix<double, 3, 6> jv_bar =
        base.rotation.transpose() * reference.com_jacobian_world();
    const Conditioning c = evaluate_conditioning(model_, data_, base, q);
    ASSERT_TRUE(c.det_J.has_value());
    EXPECT_NEAR(*c.det_J, j.determinant(), 1e-12) << s;
    EXPECT_NEAR(c.sigma_J.prod(), std::abs(j.determinant()), 1e-12) << s;
    EXPECT_NEAR(c.manipulability, std::abs(j.determinant()), 1e-12) << s;
    EXPECT_NEAR(c.sigma_J.squaredNorm(), j.squaredNorm(), 1e-12 * j.squaredNorm()) << s;
    const double largest =
        Eigen::SelfAdjointEigenSolver<Matrix6>(j.transpose() * j).eigenvalues()(5);
    EXPECT_NEAR(c.norm_J * c.norm_J, largest, 1e-12 * largest) << s;
    const double largest_com =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(jv_bar * jv_bar.transpose())
            .eigenvalues()(2);
    EXPECT_NEAR(c.norm_Jv_bar * c.norm_Jv_bar, largest_com, 1e-12 * largest_com + 1e-15) << s;
    EXPECT_NEAR(c.total_mass, 18.63, 1e-12);
    for (int i = 0; i + 1 < 12; ++i) EXPECT_GE(c.sigma_gamma(i), c.sigma_gamma(i + 1));
    // Γ is block triangular with an identity block: |det Γ| = |det J⊕|, and
    // ∏σ(Γ) = |det Γ|, ∏σ(J⊕) = |det J⊕| with J⊕ from MuJoCo's matrices.
    Matrix6 j_plus = j;
    j_plus.topRows<3>() -= r_et * base.rotation * jv_bar;
    const double det_plus = std::abs(j_plus.determinant());
    EXPECT_NEAR(c.sigma_J_plus.prod(), det_plus, 1e-12 + 1e-9 * det_plus) << s;
    EXPECT_NEAR(c.sigma_gamma.prod(), det_plus, 1e-12 + 1e-9 * det_plus) << s;
  }
}

TEST_F(ConditioningTest, SingularValuesDoNotDependOnTheBasePose) {
  const JointVector q = random_.joints();
  const Conditioning at_origin = evaluate_conditioning(model_, data_, Pose::identity(), q);
  const Conditioning moved = evaluate_conditioning(model_, data_, random_.base_pose(), q);
  EXPECT_LT((at_origin.sigma_gamma - moved.sigma_gamma).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((at_origin.sigma_J_plus - moved.sigma_J_plus).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(ConditioningTest, DefaultModelTotalMassIsBasePlusUr3Links) {
  EXPECT_NEAR(model_.total_mass(), 10.0 + 2.0 + 3.42 + 1.26 + 0.8 + 0.8 + 0.35, 1e-12);
}

}  // namespace
}  // namespace proofline::ffsm
