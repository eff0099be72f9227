// Two computing paths, one answer: the src/ffsm agents and the independent MuJoCo
// path (self-written MJCF, MuJoCo's Jacobians, its own IK) are compared number by
// number on the same parameters.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/agents/agent_runner.h"

namespace proofline::agents::testing {
namespace {

void expect_series_near(const nlohmann::json& a, const nlohmann::json& b, const std::string& name,
                        double tolerance, std::size_t count = 0) {
  const std::vector<double> ya = series_y(a, name);
  const std::vector<double> yb = series_y(b, name);
  ASSERT_EQ(ya.size(), yb.size()) << name;
  const std::size_t n = count == 0 ? ya.size() : count;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(std::isfinite(ya[i])) << name << "[" << i << "]";
    EXPECT_NEAR(ya[i], yb[i], tolerance) << name << "[" << i << "]";
  }
}

AgentRun measured(const std::string& agent, const nlohmann::json& params) {
  AgentRun run = run_agent_on(agent, job_with(params));
  EXPECT_EQ(run.exit_status, 0) << agent << ": " << run.err;
  EXPECT_TRUE(run.document.is_object()) << agent << ": " << run.out;
  return run;
}

nlohmann::json with_law(nlohmann::json params, const std::string& law) {
  params["mass_law"] = law;
  return params;
}

// At α = 1 every mass law gives the unscaled model, so the three rebuilds — two
// src/ffsm paths and the MuJoCo path — must agree there when given one standoff.
TEST(Rebuilds, AllThreeAgreeAtAlphaOneOnTheFixedBendLeg) {
  const nlohmann::json params = shipped_params("com-cancellation", "rebuilds", 0);
  const AgentRun linear = measured("rebuild-linear", with_law(params, "linear"));
  const AgentRun cubic = measured("rebuild-cubic", with_law(params, "cubic"));
  const AgentRun mujoco = measured("rebuild-mujoco", with_law(params, "linear"));
  const nlohmann::json& l = linear.document.at("metrics");
  for (const AgentRun* other : {&cubic, &mujoco}) {
    const nlohmann::json& o = other->document.at("metrics");
    for (const char* name :
         {"sigma_arm", "sigma_plus", "sigma_gamma", "gamma_over_arm", "sin_theta3"}) {
      ASSERT_EQ(series_y(l, name).size(), series_y(o, name).size());
      EXPECT_NEAR(series_y(l, name)[0], series_y(o, name)[0], 1e-9) << name;
    }
  }
}

// Same mass law, same standoff: the MuJoCo path's scaled MJCF and IK reproduce the
// src/ffsm scaling family and closed-form IK over the whole grid, on both legs.
TEST(Rebuilds, LinearAndMujocoAgreeOnBothLegsOverTheWholeGrid) {
  for (int roster : {0, 2}) {
    const nlohmann::json params =
        with_law(shipped_params("com-cancellation", "rebuilds", roster), "linear");
    const AgentRun linear = measured("rebuild-linear", params);
    const AgentRun mujoco = measured("rebuild-mujoco", params);
    for (const char* name :
         {"sigma_arm", "sigma_plus", "sigma_gamma", "gamma_over_arm", "sin_theta3",
          "standoff_sigma_arm", "standoff_sigma_gamma", "standoff_sin_theta3"}) {
      expect_series_near(linear.document.at("metrics"), mujoco.document.at("metrics"), name, 1e-9);
    }
  }
}

// rebuild-cubic takes its σ_min from Jacobians by central differences of src/ffsm's
// forward kinematics (ffsm_differences.h), rebuild-mujoco from MuJoCo's analytic ones:
// under the same (cubic) law and standoff they agree over the whole grid on both legs
// to the differences' accuracy (1e-7).
TEST(Rebuilds, CubicByDifferencesAndMujocoAgreeOverTheWholeGrid) {
  const nlohmann::json params =
      with_law(shipped_params("com-cancellation", "rebuilds", 1), "cubic");
  const AgentRun cubic = measured("rebuild-cubic", params);
  const AgentRun mujoco = measured("rebuild-mujoco", params);
  EXPECT_NE(cubic.document.at("agent")
                .at("computing_path")
                .at("engine")
                .get<std::string>()
                .find("central differences"),
            std::string::npos);
  for (const char* name : {"sigma_arm", "sigma_plus", "sigma_gamma", "standoff_sigma_arm",
                           "standoff_sigma_plus", "standoff_sigma_gamma"}) {
    expect_series_near(cubic.document.at("metrics"), mujoco.document.at("metrics"), name, 1e-7);
  }
}

nlohmann::json engine(nlohmann::json params, const std::string& name) {
  params["engine"] = name;
  return params;
}

TEST(StudyEngines, NeutralSigmaGammaIsAtTheRoundingFloorOnBoth) {
  const nlohmann::json params = shipped_params("neutral-singular", "rebuilds", 0);
  const AgentRun ffsm = measured("ffsm-study", engine(params, "ffsm"));
  const AgentRun mujoco = measured("ffsm-study", engine(params, "mujoco"));
  // Both are σ_min of an exactly singular Γ: zero up to rounding (≈ 1e-17).
  for (const char* law : {"fixed", "linear", "cubic"}) {
    const std::string name = std::string("neutral_sigma_gamma_") + law;
    expect_series_near(ffsm.document.at("metrics"), mujoco.document.at("metrics"), name, 1e-12);
  }
}

TEST(StudyEngines, DeterminantFitsAgree) {
  const nlohmann::json params = shipped_params("determinant-factorization", "rebuilds", 0);
  const AgentRun ffsm = measured("ffsm-study", engine(params, "ffsm"));
  const AgentRun mujoco = measured("ffsm-study", engine(params, "mujoco"));
  const nlohmann::json& a = ffsm.document.at("metrics");
  const nlohmann::json& b = mujoco.document.at("metrics");
  expect_series_near(a, b, "det_constant", 1e-12);
  expect_series_near(a, b, "reach_c23", 1e-9);
  expect_series_near(a, b, "reach_s234", 1e-9);
  expect_series_near(a, b, "det_fit_residual", 1e-9);
  expect_series_near(a, b, "coefficient_error", 1e-9);
}

TEST(StudyEngines, ElbowStudyAndFloorAgree) {
  const nlohmann::json params = shipped_params("elbow-law", "rebuilds", 0);
  const AgentRun ffsm = measured("ffsm-study", engine(params, "ffsm"));
  const AgentRun mujoco = measured("ffsm-study", engine(params, "mujoco"));
  const nlohmann::json& a = ffsm.document.at("metrics");
  const nlohmann::json& b = mujoco.document.at("metrics");
  expect_series_near(a, b, "elbow_ratio", 1e-9);
  // Both root finders stop at 1e-12 rad.
  // A located point carries its tolerance: {"value", "tolerance"} (agents/PROTOCOL.md §4).
  EXPECT_NEAR(a.at("theta3_floor_deg").at("value").get<double>(),
              b.at("theta3_floor_deg").at("value").get<double>(), 1e-8);
  EXPECT_LE(a.at("theta3_floor_deg").at("tolerance").get<double>(), 1e-8);
}

TEST(StudyEngines, OverfoldAgreesAcrossNumericalClosedFormAndMujoco) {
  nlohmann::json params = shipped_params("overfold", "rebuilds", 0);
  const AgentRun closed = measured("ffsm-study", engine(params, "ffsm"));
  params["ik"] = "numerical";
  const AgentRun numerical = measured("ffsm-study", engine(params, "ffsm"));
  const AgentRun mujoco = measured("ffsm-study", engine(params, "mujoco"));
  for (const AgentRun* other : {&numerical, &mujoco}) {
    expect_series_near(closed.document.at("metrics"), other->document.at("metrics"),
                       "standoff_sin_theta3", 1e-9);
    expect_series_near(closed.document.at("metrics"), other->document.at("metrics"),
                       "standoff_sigma_arm", 1e-9);
  }
}

// params.elbow_joint chooses the joint whose |sin| the legs record, on both paths: on
// the fixed-bend leg it is |sin| of that joint of q_ref at every α (joint 5 here, not
// the default joint 3), and the MuJoCo path and src/ffsm report the same.
TEST(Rebuilds, ElbowJointChoosesTheRecordedJointOnBothPaths) {
  nlohmann::json params = with_law(shipped_params("com-cancellation", "rebuilds", 0), "linear");
  params["elbow_joint"] = 5;
  const double expected = std::abs(std::sin(params["standoff"]["q_ref"][4].get<double>()));
  ASSERT_GT(std::abs(expected - std::abs(std::sin(params["standoff"]["q_ref"][2].get<double>()))),
            0.1);
  const AgentRun linear = measured("rebuild-linear", params);
  const AgentRun mujoco = measured("rebuild-mujoco", params);
  for (const AgentRun* run : {&linear, &mujoco}) {
    for (double y : series_y(run->document.at("metrics"), "sin_theta3")) {
      EXPECT_NEAR(y, expected, 1e-12);
    }
  }
  expect_series_near(linear.document.at("metrics"), mujoco.document.at("metrics"),
                     "standoff_sin_theta3", 1e-9);
}

// The over-fold peak is located on the elbow_joint's |sin| by both engines.
TEST(StudyEngines, OverfoldPeakFollowsTheElbowJoint) {
  nlohmann::json params = shipped_params("overfold", "rebuilds", 0);
  params["elbow_joint"] = "joint5";
  const AgentRun ffsm = measured("ffsm-study", engine(params, "ffsm"));
  params["ik"] = "numerical";
  const AgentRun mujoco = measured("ffsm-study", engine(params, "mujoco"));
  const nlohmann::json& f = ffsm.document.at("metrics");
  const nlohmann::json& m = mujoco.document.at("metrics");
  expect_series_near(f, m, "standoff_sin_theta3", 1e-9);
  const std::vector<double> y = series_y(f, "standoff_sin_theta3");
  const double grid_max = *std::max_element(y.begin(), y.end());
  for (const nlohmann::json* metrics : {&f, &m}) {
    // The refined peak value is |sin θ5| there: at least the grid's largest |sin θ5|.
    EXPECT_GE(metrics->at("standoff_peak_sin_theta3").get<double>(), grid_max - 1e-12);
  }
}

}  // namespace
}  // namespace proofline::agents::testing
