#include "src/orchestrator/run_plan.h"

#include <filesystem>
#include <optional>

#include "src/common/atomic_file.h"
#include "src/common/error.h"
#include "src/common/parallel_for.h"
#include "src/common/sha256.h"
#include "src/models/default_model.h"

namespace proofline::orchestrator {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::string AgentMismatch::message() const {
  const std::string where = claim_file + ": " + check.at + ": ";
  const std::string claim = "claim \"" + claim_id + "\" version " + std::to_string(claim_version);
  const std::string found = check.found();
  if (!check.registered) {
    return where + "agent identity not recorded at registration of " + claim +
           " (a ledger written before identities were recorded); running what is found now, " +
           found + " (`proofline amend " + claim_file + " --reason TEXT` records it)";
  }
  return where + "expected the agent recorded at registration of " + claim + " (" +
         check.registered->describe() + "), found " + found + " (" +
         claims::to_string(check.state) + "); run `proofline amend " + claim_file +
         " --reason TEXT` to re-record it";
}

std::string stale_agents_refusal(const std::vector<AgentMismatch>& stale) {
  if (stale.empty()) return "";
  std::string line = stale.front().message();
  if (stale.size() > 1) {
    line += " (and " + std::to_string(stale.size() - 1) + " more stale agent" +
            (stale.size() > 2 ? "s" : "") + ")";
  }
  return line + "; nothing was run (`proofline run --allow-stale-agents` runs them anyway)";
}

std::string write_default_model(const std::string& directory) {
  const std::string& xml = models::default_model_xml();
  const fs::path name = models::default_model_name();
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) throw_os_error(directory + ": cannot create the run directory", error.value());
  const fs::path path =
      fs::absolute(directory, error) /
      (name.stem().string() + "-" + sha256_hex(xml).substr(0, 16) + name.extension().string());
  if (!file_holds_exactly(path.string(), xml)) write_file_atomically(path.string(), xml);
  return path.string();
}

claims::PlanOptions plan_options_for_run(const std::string& run_directory) {
  claims::PlanOptions plan;
  plan.default_model_path = write_default_model(run_directory);
  plan.default_model_sha256 = claims::embedded_model_sha256();
  return plan;
}

PlannedRun plan_registered_claims(const std::vector<claims::RegisteredClaim>& claims,
                                  const std::string& run_directory, bool lenient) {
  claims::PlanOptions plan = plan_options_for_run(run_directory);
  plan.tolerate_missing = lenient;
  plan.agent_lookups = std::make_shared<claims::AgentLookups>();
  // Each claim is planned on its own, on every core; the results are gathered in the
  // claims' order, so the plan (and the first error when not lenient) is the same
  // for any number of threads.
  struct OneClaim {
    std::optional<ClaimJobs> jobs;
    std::vector<claims::AgentCheck> checks;
    std::string problem;
  };
  std::vector<OneClaim> each(claims.size());
  parallel_for(0, claims.size(), thread_count(0), [&](std::size_t i) {
    const claims::RegisteredVersion& latest = claims[i].latest();
    try {
      ClaimJobs jobs{claims::claim_from_registered(claims[i], latest), {}};
      jobs.jobs = claims::plan_jobs(jobs.claim, latest.version, plan);
      each[i].checks = claims::check_agents(latest.agents, jobs.jobs);
      each[i].jobs = std::move(jobs);
    } catch (const InputError& error) {
      if (!lenient) throw;
      each[i].problem = error.what();
    }
  });
  PlannedRun planned;
  planned.work.reserve(claims.size());
  for (std::size_t i = 0; i < claims.size(); ++i) {
    const claims::RegisteredClaim& claim = claims[i];
    if (!each[i].jobs) {
      planned.not_planned.emplace_back(claim.id, each[i].problem);
      continue;
    }
    for (claims::AgentCheck& check : each[i].checks) {
      if (check.state == claims::AgentState::kFresh) continue;
      const bool stale = check.stale();
      AgentMismatch mismatch{claim.id, claim.latest().version, each[i].jobs->claim.source_path,
                             std::move(check)};
      (stale ? planned.stale_agents : planned.unrecorded_agents).push_back(std::move(mismatch));
    }
    planned.work.push_back(std::move(*each[i].jobs));
  }
  return planned;
}

}  // namespace proofline::orchestrator
