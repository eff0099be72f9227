#include "tests/agents/agent_runner.h"

#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"
#include "tests/support/spawn.h"

namespace proofline::agents::testing {

using test_support::read_file;
using test_support::ScratchDirectory;

std::string agent_path(const std::string& name) {
  return std::string(proofline::test_paths::bin_dir()) + "/" + name;
}

std::string default_model_path() {
  return std::string(proofline::test_paths::source_dir()) + "/models/free_flyer_ur3_x118.xml";
}

AgentRun run_agent_args(const std::string& agent, const std::vector<std::string>& arguments) {
  const ScratchDirectory scratch("agents-test");
  const std::string out_path = scratch.file("stdout");
  const std::string err_path = scratch.file("stderr");
  const std::string path = agent_path(agent);
  const pid_t pid = test_support::spawn_program(path, arguments, {"/dev/null", out_path, err_path});
  if (pid < 0) throw std::runtime_error("cannot spawn " + path);
  const int status = test_support::wait_for_status(pid);
  AgentRun run;
  run.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_file(out_path);
  run.err = read_file(err_path);
  run.document = nlohmann::json::parse(run.out, nullptr, /*allow_exceptions=*/false);
  if (run.document.is_discarded()) run.document = nullptr;
  return run;
}

AgentRun run_agent_on(const std::string& agent, const nlohmann::json& job) {
  const ScratchDirectory scratch("agents-test");
  const std::string job_path = scratch.file("job.json");
  test_support::write_file(job_path, job.dump());
  return run_agent_args(agent, {"--job", job_path});
}

nlohmann::json job_with(const nlohmann::json& params, unsigned seed) {
  return {{"protocol", 1},
          {"job_id", "test"},
          {"claim_id", "test"},
          {"claim_hash", "test"},
          {"claim_version", 1},
          {"role", "rebuild"},
          {"roster_index", 0},
          {"params", params},
          {"model_path", default_model_path()},
          {"model_sha256", "not checked by agents"},
          {"seed", seed}};
}

nlohmann::json shipped_params(const std::string& claim, const std::string& role, int index) {
  std::ifstream in(std::string(proofline::test_paths::source_dir()) + "/claims/" + claim + ".json");
  const nlohmann::json document = nlohmann::json::parse(in);
  nlohmann::json params = document.value("study", nlohmann::json::object());
  for (const auto& [key, value] : document.at(role).at(index).at("params").items()) {
    params[key] = value;
  }
  return params;
}

std::vector<double> series_y(const nlohmann::json& metrics, const std::string& name) {
  std::vector<double> y;
  for (const nlohmann::json& value : metrics.at(name).at("y")) {
    y.push_back(value.is_null() ? std::numeric_limits<double>::quiet_NaN() : value.get<double>());
  }
  return y;
}

}  // namespace proofline::agents::testing
