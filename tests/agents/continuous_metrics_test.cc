// Points on a continuous axis are located off the grid (issue 22 §2): the over-fold
// peak α* of |sin θ3|(α) on the fixed-standoff leg, refined by each engine of ffsm-study
// in its own way (src/ffsm: golden section in the grid bracket; MuJoCo: continuation
// along its IK branch and bisection on the slope), against a dense scan of the leg that
// neither refinement uses. The standoff here is a test posture, not a shipped claim's.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/agents/agent_runner.h"

namespace proofline::agents::testing {
namespace {

nlohmann::json overfold_params(const std::string& engine, const nlohmann::json& alphas) {
  return {{"study", "overfold"},
          {"engine", engine},
          {"ik", engine == "ffsm" ? "closed-form" : "numerical"},
          {"standoff", {{"q_ref", {0.0, -1.0, 0.1, -1.0, 1.2, 0.0}}}},
          {"alpha", alphas},
          {"mass_law", "linear"}};
}

nlohmann::json coarse_grid() {
  nlohmann::json alphas = nlohmann::json::array();
  for (int i = 0; i <= 10; ++i) alphas.push_back(1.0 + 0.1 * i);
  return alphas;
}

// A refined point is {"value", "tolerance"}; a peak at an end of the range is a number.
double value_of(const nlohmann::json& metric) {
  return metric.is_object() ? metric.at("value").get<double>() : metric.get<double>();
}

nlohmann::json measured_metrics(const nlohmann::json& params) {
  const AgentRun run = run_agent_on("ffsm-study", job_with(params));
  EXPECT_EQ(run.exit_status, 0) << run.err;
  return run.document.at("metrics");
}

TEST(OverfoldPeak, BothEnginesRefineOffTheGridToTheDenseScansPeak) {
  // The dense scan: 1001 points of step 0.001, src/ffsm closed-form IK along the grid.
  nlohmann::json dense = nlohmann::json::array();
  for (int i = 0; i <= 1000; ++i) dense.push_back(1.0 + 0.001 * i);
  const nlohmann::json scan = measured_metrics(overfold_params("ffsm", dense));
  const std::vector<double> y = series_y(scan, "standoff_sin_theta3");
  const std::size_t best =
      static_cast<std::size_t>(std::max_element(y.begin(), y.end()) - y.begin());
  const double dense_peak = dense[best].get<double>();
  ASSERT_GT(best, 0u);
  ASSERT_LT(best, y.size() - 1);

  const nlohmann::json ffsm = measured_metrics(overfold_params("ffsm", coarse_grid()));
  const nlohmann::json mujoco = measured_metrics(overfold_params("mujoco", coarse_grid()));
  for (const nlohmann::json* m : {&ffsm, &mujoco}) {
    const double alpha = value_of(m->at("standoff_peak_alpha"));
    EXPECT_LE(m->at("standoff_peak_alpha").at("tolerance").get<double>(), 1e-6);
    // Within one dense step of the dense argmax, and at least as high as every dense point.
    EXPECT_NEAR(alpha, dense_peak, 0.001);
    EXPECT_GE(m->at("standoff_peak_sin_theta3").get<double>(), y[best] - 1e-12);
    // Not a point of the coarse grid (step 0.1): the grid was only the starting point.
    EXPECT_GT(std::abs(alpha * 10.0 - std::round(alpha * 10.0)), 1e-3);
  }
  EXPECT_NEAR(value_of(ffsm.at("standoff_peak_alpha")), value_of(mujoco.at("standoff_peak_alpha")),
              1e-6);
}

TEST(OverfoldPeak, BeyondThePeakStartsAtTheRefinedPeakAndMatchesTheLegOnTheGrid) {
  for (const std::string engine : {"ffsm", "mujoco"}) {
    SCOPED_TRACE(engine);
    const nlohmann::json m = measured_metrics(overfold_params(engine, coarse_grid()));
    const nlohmann::json& beyond = m.at("beyond_peak_sigma_arm");
    const double peak = value_of(m.at("standoff_peak_alpha"));
    ASSERT_TRUE(beyond.is_object());
    EXPECT_DOUBLE_EQ(beyond.at("x")[0].get<double>(), peak);
    // Every later x is a grid point beyond the peak, where the leg's own σ_min(J) and
    // σ_min(Γ) were measured independently of the refinement.
    const std::vector<double> leg_arm = series_y(m, "standoff_sigma_arm");
    const std::vector<double> leg_gamma = series_y(m, "standoff_sigma_gamma");
    const std::vector<double> arm = series_y(m, "beyond_peak_sigma_arm");
    const std::vector<double> gamma = series_y(m, "beyond_peak_sigma_gamma");
    const nlohmann::json grid = coarse_grid();
    std::size_t matched = 0;
    for (std::size_t i = 1; i < beyond.at("x").size(); ++i) {
      const double alpha = beyond.at("x")[i].get<double>();
      EXPECT_GT(alpha, peak);
      for (std::size_t g = 0; g < grid.size(); ++g) {
        if (std::abs(grid[g].get<double>() - alpha) > 1e-12) continue;
        EXPECT_NEAR(arm[i], leg_arm[g], 1e-9);
        EXPECT_NEAR(gamma[i], leg_gamma[g], 1e-9);
        ++matched;
      }
    }
    EXPECT_EQ(matched, beyond.at("x").size() - 1);
    EXPECT_GE(matched, 3u);
  }
}

// A leg whose |sin θ3| only falls has no interior peak: nothing lies "beyond" it, so
// the series is null (the rule is then undefined, INCONCLUSIVE), never a made-up one.
TEST(OverfoldPeak, NoInteriorPeakReportsNullBeyondThePeak) {
  nlohmann::json params = overfold_params("ffsm", coarse_grid());
  params["standoff"] = {{"q_ref", {0.0, -1.2, 1.9, -0.9, 1.3, 0.0}}};
  const nlohmann::json m = measured_metrics(params);
  const std::vector<double> y = series_y(m, "standoff_sin_theta3");
  ASSERT_TRUE(std::is_sorted(y.rbegin(), y.rend())) << "the test posture must only unfold";
  EXPECT_TRUE(m.at("beyond_peak_sigma_arm").is_null());
  EXPECT_DOUBLE_EQ(value_of(m.at("standoff_peak_alpha")), 1.0);
}

}  // namespace
}  // namespace proofline::agents::testing
