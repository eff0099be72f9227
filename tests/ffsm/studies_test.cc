#include "src/ffsm/studies.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "src/ffsm/kinematics.h"
#include "src/ffsm/mjcf_loader.h"
#include "src/ffsm/ur_ik.h"
#include "tests/ffsm/mujoco_reference.h"

namespace proofline::ffsm {
namespace {

const Model& default_model() {
  static const Model model = load_default_model();
  return model;
}

const MassLaw kLaws[] = {MassLaw::kFixed, MassLaw::kLinear, MassLaw::kCubic};

// σ_min(J_nu_e) by a full SVD, independent of the fast method the studies use.
double svd_sigma_min_arm(const Model& model, const JointVector& q) {
  Data data;
  forward_kinematics(model, data, Pose::identity(), q);
  const Matrix6 j = frame_jacobian(model, data, ReferenceFrame::LOCAL);
  return Eigen::JacobiSVD<Matrix6>(j).singularValues()[5];
}

TEST(FixedBendLeg, SigmaArmAndSigmaGammaRiseTogetherUnderEveryLaw) {
  for (MassLaw law : kLaws) {
    FixedBendParameters parameters;
    parameters.family.mass_law = law;
    parameters.alphas = {1.0, 2.0};
    const LegSeries leg = fixed_bend_leg(default_model(), parameters);
    const double arm_gain = leg.sigma_min_J[1] / leg.sigma_min_J[0];
    const double gamma_gain = leg.sigma_min_gamma[1] / leg.sigma_min_gamma[0];
    EXPECT_GT(arm_gain, 1.0) << mass_law_name(law);
    EXPECT_GT(gamma_gain, 1.0) << mass_law_name(law);
    EXPECT_NEAR(gamma_gain / arm_gain, 1.0, 0.25) << mass_law_name(law);
  }
}

TEST(FixedBendLeg, GammaOverArmStaysInABoundedBand) {
  for (MassLaw law : kLaws) {
    FixedBendParameters parameters;
    parameters.family.mass_law = law;
    const LegSeries leg = fixed_bend_leg(default_model(), parameters);
    const auto [low, high] =
        std::minmax_element(leg.gamma_over_arm.begin(), leg.gamma_over_arm.end());
    EXPECT_GT(*low, 0.3) << mass_law_name(law);
    EXPECT_LE(*high, 1.0) << mass_law_name(law);
    EXPECT_LT(*high / *low, 1.5) << mass_law_name(law);
  }
}

TEST(FixedBendLeg, SigmaArmIsTheSvdOfTheScaledModelAtTheHeldAngles) {
  const FixedBendParameters parameters;
  const LegSeries leg = fixed_bend_leg(default_model(), parameters);
  for (std::size_t i = 0; i < leg.alpha.size(); ++i) {
    EXPECT_EQ(leg.q[i], parameters.q);
    const Model scaled = scale(default_model(), leg.alpha[i], parameters.family.mass_law);
    EXPECT_NEAR(leg.sigma_min_J[i], svd_sigma_min_arm(scaled, parameters.q), 1e-12);
  }
}

TEST(FixedStandoffLeg, EveryPointHoldsTheCameraPose) {
  FixedStandoffParameters parameters;
  parameters.standoff = standoff_of(default_model(), parameters.reference);
  for (IkMethod method : {IkMethod::kClosedForm, IkMethod::kNumerical}) {
    parameters.method = method;
    const LegSeries leg = fixed_standoff_leg(default_model(), parameters);
    for (std::size_t i = 0; i < leg.alpha.size(); ++i) {
      ASSERT_TRUE(leg.ok[i]) << leg.note[i];
      Data data;
      forward_kinematics(scale(default_model(), leg.alpha[i], parameters.family.mass_law), data,
                         Pose::identity(), leg.q[i]);
      EXPECT_LE((data.frame_pose.translation - parameters.standoff.translation).norm(), 1e-10);
      EXPECT_LE((data.frame_pose.rotation - parameters.standoff.rotation).norm(), 1e-10);
    }
  }
}

TEST(FixedStandoffLeg, NearStraightStandoffFoldsTheElbowThroughAnInteriorMaximum) {
  FixedStandoffParameters parameters;
  parameters.reference = default_posture();
  parameters.reference[2] = 0.15;  // nearly straight elbow at α = 1
  parameters.standoff = standoff_of(default_model(), parameters.reference);
  parameters.alphas.clear();
  for (int i = 0; i <= 10; ++i) parameters.alphas.push_back(1.0 + 0.1 * i);
  const LegSeries leg = fixed_standoff_leg(default_model(), parameters);
  for (bool ok : leg.ok) ASSERT_TRUE(ok);
  const auto peak = std::max_element(leg.abs_sin_theta3.begin(), leg.abs_sin_theta3.end());
  EXPECT_NE(peak, leg.abs_sin_theta3.begin());
  EXPECT_NE(peak, leg.abs_sin_theta3.end() - 1);
  EXPECT_GT(*peak, leg.abs_sin_theta3.front());
  EXPECT_GT(*peak, leg.abs_sin_theta3.back());
}

TEST(FixedStandoffLeg, BranchContinuationStaysOnOneBranchAndBothSolversAgree) {
  FixedStandoffParameters parameters;
  parameters.standoff = standoff_of(default_model(), parameters.reference);
  parameters.method = IkMethod::kClosedForm;
  const LegSeries closed = fixed_standoff_leg(default_model(), parameters);
  parameters.method = IkMethod::kNumerical;
  const LegSeries numerical = fixed_standoff_leg(default_model(), parameters);
  const UrDhParameters dh = ur_geometry_from_model(default_model()).geometry.dh;
  const UrBranch first = ur_branch_of(dh, closed.q[0]);
  for (std::size_t i = 0; i < closed.alpha.size(); ++i) {
    ASSERT_TRUE(closed.ok[i] && numerical.ok[i]);
    UrDhParameters scaled = dh;
    scaled.a2 *= closed.alpha[i];
    scaled.a3 *= closed.alpha[i];
    EXPECT_EQ(ur_branch_of(scaled, closed.q[i]), first) << "α = " << closed.alpha[i];
    for (int j = 0; j < 6; ++j) {
      EXPECT_NEAR(wrap_angle(closed.q[i][j] - numerical.q[i][j]), 0.0, 1e-8);
    }
  }
}

TEST(FixedStandoffLeg, ClosedFormRefusesANonUrModelAndAutoFallsBackToNumerical) {
  Model tilted = default_model();
  tilted.joint_axis[3] = Vector3(0.0, 0.05, 1.0).normalized();
  FixedStandoffParameters parameters;
  parameters.standoff = standoff_of(tilted, parameters.reference);
  parameters.method = IkMethod::kClosedForm;
  try {
    fixed_standoff_leg(tilted, parameters);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("not a UR-family arm"), std::string::npos)
        << error.what();
  }
  parameters.method = IkMethod::kAuto;
  const LegSeries leg = fixed_standoff_leg(tilted, parameters);
  EXPECT_TRUE(leg.ok[0]) << leg.note[0];
  EXPECT_NE(leg.note[0].find("numerical"), std::string::npos);
}

TEST(FixedStandoffLeg, UnreachableStandoffGivesPointsWithReasons) {
  FixedStandoffParameters parameters;
  parameters.standoff.translation << 3.0, 0.0, 0.2;
  parameters.alphas = {1.0, 1.4};
  const LegSeries leg = fixed_standoff_leg(default_model(), parameters);
  for (std::size_t i = 0; i < leg.alpha.size(); ++i) {
    EXPECT_FALSE(leg.ok[i]);
    EXPECT_TRUE(std::isnan(leg.sigma_min_gamma[i]));
    EXPECT_NE(leg.note[i].find("unreachable"), std::string::npos) << leg.note[i];
  }
}

TEST(ElbowStudy, SigmaMinOverSinTheta3IsNearlyConstantNearTheStraightElbow) {
  const ElbowStudy sweep = elbow_study(default_model(), {});
  EXPECT_GT(sweep.k, 0.0);
  EXPECT_LT(sweep.spread, 0.1);
}

TEST(ElbowStudy, FloorCrossingIsWhereTheSvdSigmaMinReachesTheFloor) {
  const ElbowStudyParameters parameters;
  const ElbowStudy sweep = elbow_study(default_model(), parameters);
  for (double theta3 : {sweep.theta3_floor_positive, sweep.theta3_floor_negative}) {
    ASSERT_TRUE(std::isfinite(theta3));
    JointVector q = parameters.q;
    q[2] = theta3;
    EXPECT_NEAR(svd_sigma_min_arm(default_model(), q), parameters.sigma_floor, 1e-10);
    q[2] = 0.98 * theta3;
    EXPECT_LT(svd_sigma_min_arm(default_model(), q), parameters.sigma_floor);
  }
  EXPECT_GT(sweep.theta3_floor_positive, 0.0);
  EXPECT_LT(sweep.theta3_floor_negative, 0.0);
}

TEST(NeutralStudy, NeutralConfigurationIsSingularForEveryAlphaAndMassLaw) {
  const NeutralStudy scan = neutral_study(default_model(), {});
  ASSERT_EQ(scan.alpha.size(), 15u);
  for (std::size_t i = 0; i < scan.alpha.size(); ++i) {
    EXPECT_LT(scan.sigma_min_J[i], 1e-12) << i;
    EXPECT_LT(scan.sigma_min_J_plus[i], 1e-12) << i;
    EXPECT_LT(scan.sigma_min_gamma[i], 1e-12) << i;
    EXPECT_LT(std::abs(scan.det_J[i]), 1e-15) << i;
  }
}

TEST(DeterminantFactors, CoefficientsEqualTheLinkLengthRatiosAtEveryAlpha) {
  const DeterminantFactors factors = determinant_factors(default_model(), {});
  ASSERT_EQ(factors.alpha.size(), default_alpha_grid().size());
  EXPECT_LT(factors.max_coefficient_error, 1e-9);
  for (std::size_t i = 0; i < factors.alpha.size(); ++i) {
    EXPECT_LT(factors.relative_residual[i], 1e-9);
    EXPECT_NEAR(factors.constant[i] / factors.expected_constant[i], 1.0, 1e-9);
    EXPECT_GT(factors.samples_used[i], 100);
  }
}

TEST(DeterminantFactors, ReachCoefficientOfD5ShrinksAsOneOverAlpha) {
  const DeterminantFactors factors = determinant_factors(default_model(), {});
  for (std::size_t i = 0; i < factors.alpha.size(); ++i) {
    EXPECT_NEAR(factors.coefficient_s234[i] * factors.alpha[i], factors.coefficient_s234[0], 1e-9);
    EXPECT_NEAR(factors.coefficient_c23[i], factors.coefficient_c23[0], 1e-9);
  }
}

TEST(ComBound, GridCoversEveryStandoffLawAndAlphaWithBoundedRatios) {
  const ComBound bound = com_bound(default_model(), {});
  ASSERT_EQ(bound.alpha.size(), 3u * 3u * default_alpha_grid().size());
  for (std::size_t i = 0; i < bound.alpha.size(); ++i) {
    ASSERT_TRUE(bound.ok[i]) << i;
    EXPECT_GT(bound.com_ratio[i], 0.0);
    EXPECT_LT(bound.com_ratio[i], 1.0);
    EXPECT_GT(bound.gamma_ratio[i], 0.0);
  }
  EXPECT_LE(bound.min_gamma_ratio, bound.max_gamma_ratio);
}

// The built-in standoffs take their length from the model and fold the named elbow:
// com_bound runs on the seven-joint iiwa 14 (default scaled links 2 and 3).
TEST(ComBound, BuiltInStandoffsFollowTheModelsJointCount) {
  const std::vector<JointVector> postures = default_standoff_postures(7, 3);
  ASSERT_EQ(postures.size(), 3u);
  for (const JointVector& q : postures) ASSERT_EQ(q.size(), 7);
  EXPECT_EQ(postures[1][3], 1.2);
  EXPECT_EQ(postures[2][3], 0.15);
  EXPECT_EQ(postures[1][2], postures[0][2]);
  EXPECT_THROW(default_standoff_postures(7, 7), std::invalid_argument);

  const Model iiwa = load_model(testing::arm_path("iiwa14_free_flyer.xml"));
  ComBoundParameters parameters;
  parameters.alphas = {1.0, 1.2};
  parameters.laws = {MassLaw::kLinear};
  const ComBound bound = com_bound(iiwa, parameters);
  EXPECT_EQ(bound.alpha.size(), 3u * 2u);
}

TEST(Studies, NonPositiveOrNanAlphaIsRejectedByEveryStudy) {
  for (double bad : {0.0, -1.0, std::nan("")}) {
    FixedBendParameters bend;
    bend.alphas = {1.0, bad};
    EXPECT_THROW(fixed_bend_leg(default_model(), bend), std::invalid_argument);
    FixedStandoffParameters standoff;
    standoff.alphas = {bad};
    EXPECT_THROW(fixed_standoff_leg(default_model(), standoff), std::invalid_argument);
    NeutralStudyParameters neutral;
    neutral.alphas = {bad};
    EXPECT_THROW(neutral_study(default_model(), neutral), std::invalid_argument);
    DeterminantParameters determinant;
    determinant.alphas = {bad};
    EXPECT_THROW(determinant_factors(default_model(), determinant), std::invalid_argument);
  }
  FixedBendParameters empty;
  empty.alphas.clear();
  EXPECT_THROW(fixed_bend_leg(default_model(), empty), std::invalid_argument);
}

}  // namespace
}  // namespace proofline::ffsm
