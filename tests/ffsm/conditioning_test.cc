// The fast σ_min methods (n = 6: inverse + largest Gram eigenvalue; other n: QR first)
// against Eigen::JacobiSVD of the matrices assembled from MuJoCo's own Jacobians (or,
// where a model has no MJCF file, of ffsm's, checked against MuJoCo elsewhere), and
// evaluate_conditioning's spectra against invariants of MuJoCo's matrices.
#include "src/ffsm/conditioning.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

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

// The default model with its chain cut after `joints` hinges (the frame at the next
// joint's anchor) or grown by hinges about alternating axes before the frame: the
// n ≠ 6 paths of conditioning.h on a realistic arm.
Model with_joints(const Model& six, int joints) {
  Model m = six;
  if (joints < 6) {
    m.frame_placement = m.joint_placement[joints];
    m.joint_placement.resize(joints);
    m.joint_axis.resize(joints);
    m.link.resize(joints);
    m.joint_names.resize(joints);
  }
  for (int extra = 6; extra < joints; ++extra) {
    m.joint_placement.push_back(m.frame_placement);
    m.joint_axis.push_back(extra % 2 == 0 ? Vector3::UnitX() : Vector3::UnitY());
    m.link.push_back(LinkInertia{0.1, Vector3(0.0, 0.0, 0.01), 1e-4 * Matrix3::Identity()});
    m.joint_names.push_back("extra" + std::to_string(extra));
    m.frame_placement = Pose::identity();
    m.frame_placement.translation.z() = 0.05;
  }
  return m;
}

TEST_F(ConditioningTest, FastSigmaMinEqualsJacobiSvdOfMujocosMatrices) {
  // The reference: J, J⊕ and Γ assembled from MuJoCo's mj_jacSite, mj_jacSubtreeCom and
  // subtree CoM (mujoco_reference.h), their σ_min by Eigen::JacobiSVD.
  testing::MujocoReference reference(testing::default_model_path(), "cam");
  for (int s = 0; s < 100; ++s) {
    const Pose base = random_.base_pose();
    const JointVector q = random_.joints();
    reference.set_state(base, q);
    const testing::MujocoMatrices theirs = testing::mujoco_matrices(reference, base);
    const double j = testing::smallest_singular_value(theirs.J);
    const double j_plus = testing::smallest_singular_value(theirs.J_plus);
    const double g = testing::smallest_singular_value(theirs.gamma);
    const SigmaMinima fast = evaluate_sigma_min(model_, data_, base, q);
    EXPECT_NEAR(fast.J, j, 1e-13 + 1e-10 * j) << "sample " << s;
    EXPECT_NEAR(fast.J_plus, j_plus, 1e-13 + 1e-10 * j_plus) << "sample " << s;
    EXPECT_NEAR(fast.gamma, g, 1e-13 + 1e-10 * g) << "sample " << s;
  }
}

TEST_F(ConditioningTest, FastSigmaMinEqualsJacobiSvdOnTheScaledModelCaseThatOnceDisagreed) {
  // rebuild-cubic's fixed-standoff leg met this configuration of the α = 1.18 linear
  // model, where an earlier λ_max iteration converged to an inner eigenvalue
  // (0.2512 instead of 0.1356 for σ_min(J)). The scaled model has no MJCF file, so the
  // reference is Jacobi on the matrices ffsm built (checked against MuJoCo above).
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
  // σ_min ∝ |sin θ3|: walk θ3 down to 1e-9 rad; the fast method and Jacobi on MuJoCo's
  // matrices must agree to ~ε·‖A‖.
  testing::MujocoReference reference(testing::default_model_path(), "cam");
  JointVector q(6);
  q << 0.4, -1.1, 0.0, -0.7, 1.2, 0.3;
  for (double theta3 = 1e-1; theta3 > 1e-9; theta3 /= 10.0) {
    q[2] = theta3;
    reference.set_state(Pose::identity(), q);
    const double g = testing::smallest_singular_value(
        testing::mujoco_matrices(reference, Pose::identity()).gamma);
    const SigmaMinima fast = evaluate_sigma_min(model_, data_, Pose::identity(), q);
    EXPECT_NEAR(fast.gamma, g, 1e-14 + 1e-8 * g) << "theta3 " << theta3;
    EXPECT_LT(fast.gamma, 10.0 * theta3);
  }
}

TEST_F(ConditioningTest, QrSigmaMinEqualsJacobiSvdOnShortAndLongChains) {
  // n ≠ 6: σ_min through Householder QR (and sigma_min.h or Jacobi on R) against Jacobi
  // on the whole thin matrix, J (6×n), J⊕ and Γ (12×(6+n)), at random postures.
  int compared = 0;
  for (int n : {1, 3, 5, 7, 8, 12}) {
    const Model m = with_joints(model_, n);
    ASSERT_EQ(m.joints(), n);
    for (int s = 0; s < 30; ++s) {
      const Pose base = random_.base_pose();
      const JointVector q = random_.joints(n);
      const SigmaMinima fast = evaluate_sigma_min(m, data_, base, q);
      gamma(m, data_);
      const double j = testing::smallest_singular_value(Eigen::MatrixXd(data_.J));
      const double j_plus = testing::smallest_singular_value(Eigen::MatrixXd(data_.J_plus));
      const double g = testing::smallest_singular_value(Eigen::MatrixXd(data_.gamma));
      EXPECT_NEAR(fast.J, j, 1e-13 + 1e-10 * j) << "n " << n << " sample " << s;
      EXPECT_NEAR(fast.J_plus, j_plus, 1e-13 + 1e-10 * j_plus) << "n " << n << " sample " << s;
      EXPECT_NEAR(fast.gamma, g, 1e-13 + 1e-10 * g) << "n " << n << " sample " << s;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 6 * 30);
}

TEST_F(ConditioningTest, QrSigmaMinStaysAccurateAtTheElbowSingularityOfASevenJointArm) {
  // A seventh hinge before the frame; θ3 walks down to the elbow. Whatever σ_min does
  // there, the QR path must agree with Jacobi on the thin matrix to ~ε·‖A‖.
  const Model seven = with_joints(model_, 7);
  JointVector q(7);
  q << 0.4, -1.1, 0.0, -0.7, 1.2, 0.3, 0.5;
  for (double theta3 = 1e-1; theta3 > 1e-9; theta3 /= 10.0) {
    q[2] = theta3;
    const SigmaMinima fast = evaluate_sigma_min(seven, data_, Pose::identity(), q);
    gamma(seven, data_);
    const double j = testing::smallest_singular_value(Eigen::MatrixXd(data_.J));
    const double g = testing::smallest_singular_value(Eigen::MatrixXd(data_.gamma));
    EXPECT_NEAR(fast.J, j, 1e-14 + 1e-8 * j) << "theta3 " << theta3;
    EXPECT_NEAR(fast.gamma, g, 1e-14 + 1e-8 * g) << "theta3 " << theta3;
  }
}

TEST_F(ConditioningTest, PairOfConfigurationsEqualsTwoSingleEvaluationsAndMujoco) {
  // evaluate_sigma_min_pair (the map's neighbouring cells; n = 6: the four 6×6 and the
  // two Γ in SIMD lanes) must give each configuration's single evaluation bit for bit,
  // and agree with Jacobi SVD of MuJoCo's matrices: at random postures, approaching the
  // elbow singularity in one lane only, and at the neutral pose (J⊕ exactly singular:
  // its lane reads 0, the other unaffected).
  testing::MujocoReference reference(testing::default_model_path(), "cam");
  std::vector<std::pair<JointVector, JointVector>> pairs;
  for (int s = 0; s < 40; ++s) pairs.emplace_back(random_.joints(), random_.joints());
  JointVector elbow(6);
  elbow << 0.4, -1.1, 0.0, -0.7, 1.2, 0.3;
  for (double theta3 = 1e-1; theta3 > 1e-9; theta3 /= 10.0) {
    elbow[2] = theta3;
    pairs.emplace_back(elbow, random_.joints());
  }
  pairs.emplace_back(random_.joints(), joint_vector(6, 0.0));
  int compared = 0;
  for (const auto& [q0, q1] : pairs) {
    for (const Pose& base : {Pose::identity(), random_.base_pose()}) {
      SigmaMinima s0, s1;
      evaluate_sigma_min_pair(model_, data_, base, q0, q1, s0, s1);
      int lane = 0;
      for (const auto& [q, s] : {std::pair{q0, s0}, std::pair{q1, s1}}) {
        const SigmaMinima single = evaluate_sigma_min(model_, data_, base, q);
        EXPECT_EQ(s.J, single.J) << compared << " lane " << lane;
        EXPECT_EQ(s.J_plus, single.J_plus) << compared << " lane " << lane;
        EXPECT_EQ(s.gamma, single.gamma) << compared << " lane " << lane;
        reference.set_state(base, q);
        const testing::MujocoMatrices theirs = testing::mujoco_matrices(reference, base);
        const double j = testing::smallest_singular_value(theirs.J);
        const double j_plus = testing::smallest_singular_value(theirs.J_plus);
        const double g = testing::smallest_singular_value(theirs.gamma);
        EXPECT_NEAR(s.J, j, 1e-14 + 1e-8 * j) << compared << " lane " << lane;
        EXPECT_NEAR(s.J_plus, j_plus, 1e-14 + 1e-8 * j_plus) << compared << " lane " << lane;
        EXPECT_NEAR(s.gamma, g, 1e-14 + 1e-8 * g) << compared << " lane " << lane;
        ++lane;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 2 * static_cast<int>(pairs.size()));
  EXPECT_GE(pairs.size(), 40u + 8u + 1u);
  // The neutral pose's J⊕ has an exactly zero LU pivot: 0, as for one evaluation.
  SigmaMinima s0, s1;
  evaluate_sigma_min_pair(model_, data_, Pose::identity(), random_.joints(), joint_vector(6, 0.0),
                          s0, s1);
  EXPECT_GT(s0.gamma, 0.0);
  EXPECT_LT(s1.gamma, 1e-15);
}

TEST_F(ConditioningTest, PairOfConfigurationsOnOtherChainLengths) {
  // n ≠ 6 evaluates the pair one after the other: still each single result exactly.
  for (int n : {5, 7}) {
    const Model m = with_joints(model_, n);
    for (int s = 0; s < 5; ++s) {
      const JointVector q0 = random_.joints(n), q1 = random_.joints(n);
      SigmaMinima s0, s1;
      evaluate_sigma_min_pair(m, data_, Pose::identity(), q0, q1, s0, s1);
      const SigmaMinima e0 = evaluate_sigma_min(m, data_, Pose::identity(), q0);
      const SigmaMinima e1 = evaluate_sigma_min(m, data_, Pose::identity(), q1);
      EXPECT_EQ(s0.J, e0.J);
      EXPECT_EQ(s0.gamma, e0.gamma);
      EXPECT_EQ(s1.J_plus, e1.J_plus);
      EXPECT_EQ(s1.gamma, e1.gamma);
    }
    SigmaMinima s0, s1;
    EXPECT_THROW(evaluate_sigma_min_pair(m, data_, Pose::identity(), random_.joints(n),
                                         random_.joints(n + 1), s0, s1),
                 std::invalid_argument);
  }
}

TEST_F(ConditioningTest, FourConfigurationsEqualFourSingleEvaluationsOnBothBuilds) {
  // evaluate_sigma_min_quad (n = 6: eight 6×6 and four Γ in four-lane AVX2 vectors
  // where the CPU has them) gives each configuration's single evaluation bit for bit,
  // with the AVX2 kernels and without (set_four_lanes), with and without hinge factors
  // handed in, and agrees with Jacobi SVD of MuJoCo's matrices: random postures, the
  // elbow singularity approached in one lane, the neutral pose (J⊕ exactly singular).
  testing::MujocoReference reference(testing::default_model_path(), "cam");
  std::vector<std::array<JointVector, 4>> quads;
  for (int s = 0; s < 20; ++s) {
    quads.push_back({random_.joints(), random_.joints(), random_.joints(), random_.joints()});
  }
  JointVector elbow(6);
  elbow << 0.4, -1.1, 0.0, -0.7, 1.2, 0.3;
  for (double theta3 = 1e-1; theta3 > 1e-9; theta3 /= 10.0) {
    elbow[2] = theta3;
    quads.push_back({random_.joints(), random_.joints(), elbow, random_.joints()});
  }
  quads.push_back({joint_vector(6, 0.0), random_.joints(), random_.joints(), elbow});
  const bool cpu_has_four_lanes = four_lanes();
  ::testing::Test::RecordProperty("four_lanes", cpu_has_four_lanes ? "AVX2" : "SSE2 only");
  int compared = 0;
  for (const std::array<JointVector, 4>& q : quads) {
    const Pose base = compared % 2 == 0 ? Pose::identity() : random_.base_pose();
    std::array<HingeFactors, 4> factors;
    for (int c = 0; c < 4; ++c) {
      for (int k = 0; k < 6; ++k) set_hinge_factor(model_, k, q[c][k], factors[c]);
    }
    const std::array<const HingeFactors*, 4> factor_pointers = {&factors[0], &factors[1],
                                                                &factors[2], &factors[3]};
    std::array<std::array<SigmaMinima, 4>, 3> runs;
    set_four_lanes(true);
    evaluate_sigma_min_quad(model_, data_, base, {&q[0], &q[1], &q[2], &q[3]}, runs[0]);
    evaluate_sigma_min_quad(model_, data_, base, {&q[0], &q[1], &q[2], &q[3]}, runs[1],
                            &factor_pointers);
    set_four_lanes(false);
    EXPECT_FALSE(four_lanes());
    evaluate_sigma_min_quad(model_, data_, base, {&q[0], &q[1], &q[2], &q[3]}, runs[2]);
    set_four_lanes(true);
    EXPECT_EQ(four_lanes(), cpu_has_four_lanes);
    for (int c = 0; c < 4; ++c) {
      const SigmaMinima single = evaluate_sigma_min(model_, data_, base, q[c]);
      for (const std::array<SigmaMinima, 4>& run : runs) {
        EXPECT_EQ(run[c].J, single.J) << compared << " lane " << c;
        EXPECT_EQ(run[c].J_plus, single.J_plus) << compared << " lane " << c;
        EXPECT_EQ(run[c].gamma, single.gamma) << compared << " lane " << c;
      }
      reference.set_state(base, q[c]);
      const testing::MujocoMatrices theirs = testing::mujoco_matrices(reference, base);
      const double j = testing::smallest_singular_value(theirs.J);
      const double j_plus = testing::smallest_singular_value(theirs.J_plus);
      const double g = testing::smallest_singular_value(theirs.gamma);
      EXPECT_NEAR(runs[0][c].J, j, 1e-14 + 1e-8 * j) << compared << " lane " << c;
      EXPECT_NEAR(runs[0][c].J_plus, j_plus, 1e-14 + 1e-8 * j_plus) << compared << " lane " << c;
      EXPECT_NEAR(runs[0][c].gamma, g, 1e-14 + 1e-8 * g) << compared << " lane " << c;
    }
    ++compared;
  }
  EXPECT_GE(compared, 20 + 8 + 1);
  // The neutral pose (lane 0 of the last quad): J⊕ singular, σ_min(Γ) = 0 there only.
  std::array<SigmaMinima, 4> last;
  const std::array<JointVector, 4>& q = quads.back();
  evaluate_sigma_min_quad(model_, data_, Pose::identity(), {&q[0], &q[1], &q[2], &q[3]}, last);
  EXPECT_LT(last[0].gamma, 1e-15);
  EXPECT_GT(last[1].gamma, 0.0);
  // n ≠ 6: one after the other, still each single result exactly; a wrong length throws.
  for (int n : {5, 7}) {
    const Model m = with_joints(model_, n);
    const std::array<JointVector, 4> q4 = {random_.joints(n), random_.joints(n), random_.joints(n),
                                           random_.joints(n)};
    std::array<SigmaMinima, 4> s;
    evaluate_sigma_min_quad(m, data_, Pose::identity(), {&q4[0], &q4[1], &q4[2], &q4[3]}, s);
    for (int c = 0; c < 4; ++c) {
      const SigmaMinima e = evaluate_sigma_min(m, data_, Pose::identity(), q4[c]);
      EXPECT_EQ(s[c].J, e.J);
      EXPECT_EQ(s[c].J_plus, e.J_plus);
      EXPECT_EQ(s[c].gamma, e.gamma);
    }
    const JointVector wrong = random_.joints(n + 1);
    EXPECT_THROW(
        evaluate_sigma_min_quad(m, data_, Pose::identity(), {&q4[0], &q4[1], &wrong, &q4[3]}, s),
        std::invalid_argument);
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
    // Every singular value, against the square roots of the Gram eigenvalues of
    // MuJoCo's matrices (a self-adjoint eigen solve, not an SVD): agree to ~ε·σ_max².
    const testing::MujocoMatrices theirs = testing::mujoco_matrices(reference, base);
    const auto gram_sigma = [](const Eigen::MatrixXd& a) {
      const Eigen::VectorXd l =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a.transpose() * a).eigenvalues();
      return Eigen::VectorXd(l.reverse().cwiseMax(0.0).cwiseSqrt());
    };
    const Eigen::VectorXd sigma_j = gram_sigma(theirs.J);
    const Eigen::VectorXd sigma_gamma = gram_sigma(theirs.gamma);
    ASSERT_EQ(c.sigma_J.size(), 6);
    ASSERT_EQ(c.sigma_gamma.size(), 12);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(c.sigma_J(i), sigma_j(i), 1e-9 * sigma_j(0) / std::max(sigma_j(i), 1e-3)) << s;
    }
    for (int i = 0; i < 12; ++i) {
      EXPECT_NEAR(c.sigma_gamma(i), sigma_gamma(i),
                  1e-9 * sigma_gamma(0) / std::max(sigma_gamma(i), 1e-3))
          << s;
    }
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
