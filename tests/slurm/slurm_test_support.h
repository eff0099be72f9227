#pragma once
// Helpers shared by the Slurm tests: scratch directories, the test agents, claims
// written on the fly, and whether a Slurm cluster can be used here.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "src/claims/claim.h"
#include "src/claims/plan.h"
#include "src/common/sha256.h"
#include "src/models/default_model.h"
#include "src/orchestrator/process.h"
#include "src/orchestrator/run_plan.h"
#include "src/orchestrator/runner.h"
#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"
#include "tests/support/toy_claim.h"

namespace proofline::orchestrator::slurm_testing {

/// Scratch directories named proofline-slurm-test-XXXXXX.
class ScratchDirectory : public test_support::ScratchDirectory {
 public:
  ScratchDirectory() : test_support::ScratchDirectory("proofline-slurm-test") {}
};

using test_support::read_file;
using test_support::write_file;

/// A test agent (tests/slurm/agents/NAME), by absolute path.
inline std::string agent(const std::string& name) {
  return std::string(proofline::test_paths::source_dir()) + "/tests/slurm/agents/" + name;
}

/// Writes a claim file for the docs/design.md §4 toy rule with the given agents (absolute
/// paths) as rebuilds and skeptics, and loads it.
inline claims::Claim toy_claim(const std::string& directory, const std::string& id,
                               const std::vector<std::string>& rebuilds,
                               const std::vector<std::string>& skeptics = {}) {
  nlohmann::json document = test_support::toy_claim_document(id);
  int k = 0;
  for (const std::string& path : rebuilds)
    document["rebuilds"].push_back({{"agent", path}, {"params", {{"k", ++k}}}});
  for (const std::string& path : skeptics)
    document["skeptics"].push_back({{"agent", path}, {"params", {{"k", ++k}}}});
  const std::string file = directory + "/" + id + ".json";
  write_file(file, document.dump(2));
  return claims::load_claim_file(file);
}

/// The claim's jobs, planned against the embedded default model, written at plan
/// time into `run_directory` (a local run of the same jobs in a run directory of its
/// own copies the model from there and checks its hash, as it does for any model).
inline ClaimJobs planned(const claims::Claim& claim, const std::string& run_directory) {
  claims::PlanOptions options = plan_options_for_run(run_directory);
  options.use_default_agent_directories = false;
  return ClaimJobs{claim, claims::plan_jobs(claim, 1, options)};
}

/// An executable on $PATH, or "".
inline std::string on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream directories(path ? path : "");
  std::string directory;
  while (std::getline(directories, directory, ':')) {
    const std::string candidate = directory + "/" + program;
    if (!directory.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

/// Runs a program found on PATH; its stdout (empty when it failed).
inline ProcessResult run_tool(const std::string& program, const std::vector<std::string>& args) {
  ProcessSpec spec;
  spec.executable = on_path(program);
  spec.arguments = args;
  spec.working_directory = "/";
  spec.timeout = std::chrono::seconds(60);
  return run_process(spec);
}

/// Why no Slurm cluster can be used from here, or "" when one answers and has a
/// usable node. (scripts/slurm-local start provides one on this machine.)
inline std::string slurm_unavailable_reason() {
  if (on_path("sbatch").empty()) {
    return "the Slurm client (sbatch) is not installed; `scripts/slurm-local start` installs "
           "slurm-wlm and munge and starts a single-node cluster";
  }
  const ProcessResult ping = run_tool("scontrol", {"ping"});
  if (ping.termination != Termination::kExited || ping.exit_code != 0) {
    return "no Slurm controller answers `scontrol ping` (SLURM_CONF=" +
           std::string(std::getenv("SLURM_CONF") ? std::getenv("SLURM_CONF") : "unset") +
           "); start one with `scripts/slurm-local start` and "
           "`eval \"$(scripts/slurm-local env)\"`";
  }
  const ProcessResult nodes = run_tool("sinfo", {"--noheader", "--format=%T"});
  const std::string& states = nodes.stdout_text;
  if (states.find("idle") == std::string::npos && states.find("mix") == std::string::npos &&
      states.find("alloc") == std::string::npos) {
    return "the Slurm controller answers but no node is idle, mixed or allocated (sinfo: " +
           states + ")";
  }
  return "";
}

/// True when the test environment promises a cluster (CI exports PROOFLINE_SLURM=1
/// after `scripts/slurm-local start` succeeded): then a missing cluster fails the
/// test instead of skipping it.
inline bool slurm_required() {
  const char* value = std::getenv("PROOFLINE_SLURM");
  return value && std::string(value) == "1";
}

}  // namespace proofline::orchestrator::slurm_testing

/// Skips the test, saying why, when no cluster can be used; fails it instead when
/// PROOFLINE_SLURM=1 promised one.
#define PROOFLINE_REQUIRE_SLURM()                                                                 \
  do {                                                                                            \
    const std::string why = ::proofline::orchestrator::slurm_testing::slurm_unavailable_reason(); \
    if (!why.empty()) {                                                                           \
      if (::proofline::orchestrator::slurm_testing::slurm_required()) {                           \
        FAIL() << "PROOFLINE_SLURM=1 but " << why;                                                \
      }                                                                                           \
      GTEST_SKIP() << "SKIPPED: " << why;                                                         \
    }                                                                                             \
  } while (false)
