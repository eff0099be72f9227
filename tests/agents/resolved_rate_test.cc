// The closed-loop resolved-rate agents of elbow-parks-near-zero (agents/resolved_rate/):
// MuJoCo's simulation (mj_step, free base, a hinge-rate servo) and the rebuild on
// src/ffsm (zero-momentum base twist, its own RK4) run as processes on one posture
// and agree; each one's task error decays as the closed form of its loop predicts;
// the elbow they record is the claim's elbow_joint; bad params are refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "src/common/angles.h"
#include "tests/agents/agent_runner.h"

namespace proofline::agents::testing {
namespace {

const char* const kAgents[] = {"resolved-rate-mujoco", "resolved-rate-ffsm"};

// The claim's study with one given initial posture instead of the random walks.
nlohmann::json params_from(const nlohmann::json& posture, double duration) {
  nlohmann::json params = shipped_params("elbow-parks-near-zero", "rebuilds", 0);
  params["initial_postures"] = nlohmann::json::array({posture});
  params["duration"] = duration;
  return params;
}

nlohmann::json measured(const std::string& agent, const nlohmann::json& params) {
  const AgentRun run = run_agent_on(agent, job_with(params));
  EXPECT_EQ(run.exit_status, 0) << agent << ": " << run.err;
  for (const nlohmann::json& c : run.document.at("checks")) {
    EXPECT_TRUE(c.at("passed").get<bool>()) << agent << ": " << c.dump();
  }
  return run.document;
}

TEST(ResolvedRate, MujocoSimulationAndFfsmRebuildAgreeFromOnePosture) {
  // Tolerances: the MuJoCo servo (time constant 0.02 s) lags q̇_cmd by about that much
  // while the elbow moves at up to ~0.5 rad/s, so the histories may differ by ~0.6°
  // in the transient (2° allowed); once settled they must meet (0.1°).
  const nlohmann::json posture = {0.3, -0.8, 0.6, -0.5, 0.9, 0.2};
  const nlohmann::json params = params_from(posture, 15.0);
  const nlohmann::json a = measured(kAgents[0], params).at("metrics");
  const nlohmann::json b = measured(kAgents[1], params).at("metrics");
  const std::vector<double> ea = series_y(a, "elbow_abs_deg"), eb = series_y(b, "elbow_abs_deg");
  const std::vector<double> ta = series_y(a, "task_error"), tb = series_y(b, "task_error");
  ASSERT_EQ(ea.size(), 31u);  // t = 0, 0.5, ..., 15
  ASSERT_EQ(eb.size(), ea.size());
  EXPECT_NEAR(ea.front(), 0.6 / kDegree, 1e-9);
  EXPECT_NEAR(eb.front(), 0.6 / kDegree, 1e-9);
  double worst = 0.0, worst_error = 0.0;
  for (std::size_t i = 0; i < ea.size(); ++i) {
    worst = std::max(worst, std::abs(ea[i] - eb[i]));
    worst_error = std::max(worst_error, std::abs(ta[i] - tb[i]));
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_NEAR(ea.back(), eb.back(), 0.1);
  EXPECT_LE(worst_error, 0.02);
  // The elbow really moved (a history that stayed put would agree trivially).
  EXPECT_GT(*std::max_element(ea.begin(), ea.end()) - ea.front(), 20.0);
}

// Near the target, undamped and uncapped, the loop is linear: the camera twist is
// ν = J*·q̇, so with q̇ = K·J*⁻¹e the error obeys ė = −ν. The src/ffsm rebuild sets
// q̇ = q̇_cmd exactly: ‖e(t)‖ = ‖e₀‖·exp(−K t). MuJoCo's servo makes ν̇ = (K e − ν)/τ,
// so τ ë + ė + K e = 0 from rest: ‖e(t)‖ = ‖e₀‖(s₂e^{s₁t} − s₁e^{s₂t})/(s₂ − s₁),
// s₁,₂ = (−1 ± √(1 − 4Kτ))/(2τ). Both to first order in ‖e₀‖ ≈ 0.04.
TEST(ResolvedRate, TaskErrorDecaysAsTheClosedFormOfEachLoopPredicts) {
  constexpr double kGain = 1.5;
  nlohmann::json q = shipped_params("elbow-parks-near-zero", "rebuilds", 0)["standoff"]["q_ref"];
  for (auto& v : q) v = v.get<double>() + 0.01;
  nlohmann::json params = params_from(q, 3.0);
  params["damping"] = 0.0;
  params["max_joint_speed"] = 100.0;
  params["gain"] = kGain;
  for (const char* agent : kAgents) {
    const nlohmann::json document = measured(agent, params);
    const nlohmann::json& notes = document.at("notes");
    const std::vector<double> e = series_y(document.at("metrics"), "task_error");
    const nlohmann::json& t = document.at("metrics").at("task_error").at("x");
    ASSERT_EQ(e.size(), 7u);
    ASSERT_GT(e[0], 0.02);
    const bool servo = notes.contains("servo_time_constant");
    const double tau = servo ? notes.at("servo_time_constant").get<double>() : 0.0;
    const double root = std::sqrt(1.0 - 4.0 * kGain * tau);
    const double s1 = servo ? (-1.0 + root) / (2.0 * tau) : -kGain;
    const double s2 = servo ? (-1.0 - root) / (2.0 * tau) : 0.0;
    for (std::size_t i = 1; i < e.size(); ++i) {
      const double time = t[i].get<double>();
      const double predicted =
          servo ? e[0] * (s2 * std::exp(s1 * time) - s1 * std::exp(s2 * time)) / (s2 - s1)
                : e[0] * std::exp(s1 * time);
      EXPECT_NEAR(e[i] / predicted, 1.0, servo ? 5e-3 : 1e-3) << agent << " at t = " << time;
    }
    // The decay is the gain's: at K = 1.5 the error is well below exp(−t) at t = 3.
    EXPECT_LT(e.back(), 0.5 * e[0] * std::exp(-3.0)) << agent;
  }
}

TEST(ResolvedRate, TheRecordedElbowIsTheJobsElbowJoint) {
  const nlohmann::json posture = {0.3, -0.8, 0.6, -0.5, 0.9, 0.2};
  for (const char* agent : kAgents) {
    nlohmann::json params = params_from(posture, 0.5);
    params["elbow_joint"] = 5;
    EXPECT_NEAR(series_y(measured(agent, params).at("metrics"), "elbow_abs_deg").front(),
                0.9 / kDegree, 1e-9)
        << agent;
    params["elbow_joint"] = "joint2";
    EXPECT_NEAR(series_y(measured(agent, params).at("metrics"), "elbow_abs_deg").front(),
                0.8 / kDegree, 1e-9)
        << agent;
  }
}

TEST(ResolvedRate, BadParamsAreOneLineAndExitTwo) {
  for (const char* agent : kAgents) {
    nlohmann::json params = params_from({0.1, 0.2, 0.3, 0.4, 0.5}, 1.0);
    AgentRun run = run_agent_on(agent, job_with(params));
    EXPECT_EQ(run.exit_status, 2) << agent;
    EXPECT_NE(run.err.find("$.params.initial_postures[0]: expected 6 angles"), std::string::npos)
        << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;

    params = params_from({0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, 1.0);
    params["damping"] = -0.1;
    run = run_agent_on(agent, job_with(params));
    EXPECT_EQ(run.exit_status, 2) << agent;
    EXPECT_NE(run.err.find("$.params.damping: expected a number >= 0"), std::string::npos)
        << run.err;

    params["damping"] = 0.01;
    params["sample_every"] = 2.0;
    run = run_agent_on(agent, job_with(params));
    EXPECT_EQ(run.exit_status, 2) << agent;
    EXPECT_NE(run.err.find("$.params.sample_every: expected at most the duration"),
              std::string::npos)
        << run.err;
  }
}

}  // namespace
}  // namespace proofline::agents::testing
