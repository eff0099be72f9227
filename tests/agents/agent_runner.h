#pragma once
// Running a built agent as its own process on a job document, for the agent tests.

#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/build_paths.h"

namespace proofline::agents::testing {

struct AgentRun {
  int exit_status = -1;  ///< -1 when killed by a signal
  std::string out;
  std::string err;
  /// stdout parsed (null when it is not JSON).
  nlohmann::json document;
};

/// The built agent's absolute path (proofline::test_paths::bin_dir()/name).
std::string agent_path(const std::string& name);
/// The shipped default model.
std::string default_model_path();

/// Writes `job` to a fresh temporary file and runs `agent --job FILE` there.
AgentRun run_agent_on(const std::string& agent, const nlohmann::json& job);
/// Runs `agent` with exactly `arguments` (no shell).
AgentRun run_agent_args(const std::string& agent, const std::vector<std::string>& arguments);

/// A protocol-v1 job document for `params` on the default model.
nlohmann::json job_with(const nlohmann::json& params, unsigned seed = 2838212071u);

/// params of roster entry `index` of `role` ("rebuilds"/"skeptics") in claims/CLAIM.json:
/// the claim's study with the agent's params laid over it.
nlohmann::json shipped_params(const std::string& claim, const std::string& role, int index);

/// The y values of series `name` in `metrics` (NaN for null).
std::vector<double> series_y(const nlohmann::json& metrics, const std::string& name);

}  // namespace proofline::agents::testing
