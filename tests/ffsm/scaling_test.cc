#include "src/ffsm/scaling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "src/ffsm/mjcf_loader.h"
#include "src/ffsm/ur_dh.h"

namespace proofline::ffsm {
namespace {

void expect_same_inertia(const LinkInertia& a, const LinkInertia& b, const std::string& what) {
  EXPECT_EQ(a.mass, b.mass) << what;
  EXPECT_EQ(a.com, b.com) << what;
  EXPECT_EQ(a.inertia, b.inertia) << what;
}

void expect_same_pose(const Pose& a, const Pose& b, const std::string& what) {
  EXPECT_EQ(a.rotation, b.rotation) << what;
  EXPECT_EQ(a.translation, b.translation) << what;
}

class ScaleIdentity : public ::testing::TestWithParam<MassLaw> {};

TEST_P(ScaleIdentity, AlphaOneReturnsTheModelUnchangedInEveryField) {
  const Model model = load_default_model();
  for (bool every_length : {false, true}) {
    ScaleOptions options;
    options.every_length = every_length;
    const Model same = scale(model, 1.0, GetParam(), options);
    EXPECT_EQ(same.name, model.name);
    EXPECT_EQ(same.source, model.source);
    EXPECT_EQ(same.base_name, model.base_name);
    EXPECT_EQ(same.frame_name, model.frame_name);
    expect_same_inertia(same.base, model.base, "base");
    for (int i = 0; i < 6; ++i) {
      const std::string index = std::to_string(i);
      expect_same_pose(same.joint_placement[i], model.joint_placement[i], "placement " + index);
      EXPECT_EQ(same.joint_axis[i], model.joint_axis[i]) << index;
      expect_same_inertia(same.link[i], model.link[i], "link " + index);
      EXPECT_EQ(same.joint_names[i], model.joint_names[i]) << index;
    }
    expect_same_pose(same.frame_placement, model.frame_placement, "frame");
  }
}

INSTANTIATE_TEST_SUITE_P(EveryLaw, ScaleIdentity,
                         ::testing::Values(MassLaw::kFixed, MassLaw::kLinear, MassLaw::kCubic));

TEST(Scale, TotalMassFollowsEachLawsExponent) {
  const Model model = load_default_model();
  const double scaled_links = model.link[1].mass + model.link[2].mass;
  const double rest = model.total_mass() - scaled_links;
  for (MassLaw law : {MassLaw::kFixed, MassLaw::kLinear, MassLaw::kCubic}) {
    const double k = law == MassLaw::kFixed ? 0.0 : law == MassLaw::kLinear ? 1.0 : 3.0;
    for (double alpha : {0.5, 1.4, 2.0}) {
      EXPECT_NEAR(scale(model, alpha, law).total_mass(), rest + std::pow(alpha, k) * scaled_links,
                  1e-12)
          << mass_law_name(law) << " α=" << alpha;
    }
  }
}

TEST(Scale, EveryLengthOptionScalesTheMassOfEveryLink) {
  const Model model = load_default_model();
  ScaleOptions options;
  options.every_length = true;
  const double arm = model.total_mass() - model.base.mass;
  EXPECT_NEAR(scale(model, 1.7, MassLaw::kCubic, options).total_mass(),
              model.base.mass + std::pow(1.7, 3) * arm, 1e-12);
}

TEST(Scale, OnlyA2AndA3ChangeInTheDhTable) {
  const Model model = load_default_model();
  const DhTable before = dh_table_from_model(model);
  const DhTable after = dh_table_from_model(scale(model, 1.4, MassLaw::kLinear));
  for (int i = 0; i < 6; ++i) {
    const double factor = (i == 1 || i == 2) ? 1.4 : 1.0;
    EXPECT_NEAR(after.a[i], factor * before.a[i], 1e-15) << "a" << i + 1;
    EXPECT_NEAR(after.d[i], before.d[i], 1e-15) << "d" << i + 1;
    EXPECT_NEAR(after.alpha[i], before.alpha[i], 1e-15) << "alpha" << i + 1;
  }
}

TEST(Scale, CubicLawInertiaIsTheScaledSolidCylinder) {
  const Model model = load_default_model();
  const double alpha = 1.7;
  const Model scaled = scale(model, alpha, MassLaw::kCubic);
  // Link 2 of the default model lies along x with length |a2|, radius 0.04.
  const double m = model.link[1].mass * alpha * alpha * alpha;
  const double r = 0.04 * alpha;
  const double length = std::abs(model.joint_placement[2].translation.x()) * alpha;
  const Matrix3& inertia = scaled.link[1].inertia;
  EXPECT_NEAR(inertia(0, 0), m * r * r / 2.0, 1e-9);
  EXPECT_NEAR(inertia(1, 1), m * (3 * r * r + length * length) / 12.0, 1e-9);
  EXPECT_NEAR(inertia(2, 2), m * (3 * r * r + length * length) / 12.0, 1e-9);
  EXPECT_NEAR(inertia(0, 1), 0.0, 1e-15);
  EXPECT_TRUE(scaled.link[1].com.isApprox(alpha * model.link[1].com, 1e-15));
}

TEST(Scale, BaseMassOverrideKeepsTheBaseShape) {
  const Model model = load_default_model();
  ScaleOptions options;
  options.base_mass = 25.0;
  const Model heavy = scale(model, 1.0, MassLaw::kLinear, options);
  EXPECT_EQ(heavy.base.mass, 25.0);
  EXPECT_TRUE(heavy.base.inertia.isApprox(model.base.inertia * 2.5, 1e-14));
}

TEST(Scale, NonPositiveOrNanAlphaIsRejected) {
  const Model model = load_default_model();
  for (double alpha : {0.0, -1.0, std::nan(""), double(INFINITY)}) {
    EXPECT_THROW(scale(model, alpha, MassLaw::kLinear), std::invalid_argument) << alpha;
  }
}

TEST(Scale, MassLawNamesRoundTripAndUnknownNamesAreRefused) {
  for (MassLaw law : {MassLaw::kFixed, MassLaw::kLinear, MassLaw::kCubic}) {
    EXPECT_EQ(parse_mass_law(mass_law_name(law)), law);
  }
  EXPECT_FALSE(parse_mass_law("quadratic").has_value());
}

}  // namespace
}  // namespace proofline::ffsm
