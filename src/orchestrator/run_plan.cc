#include "src/orchestrator/run_plan.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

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
  // Each claim is planned on its own, on every core, into its own place; the results
  // are gathered in the claims' order, so the plan (and the first error when not
  // lenient) is the same for any number of threads. A claim planned stays where it
  // was made (at 10^4 claims, moving each into another vector was a serial 4 % of an
  // idle run's CPU).
  std::vector<ClaimJobs> work(claims.size());
  std::vector<std::vector<claims::AgentCheck>> checks(claims.size());
  std::vector<std::optional<std::string>> problems(claims.size());
  parallel_for(0, claims.size(), thread_count(0), [&](std::size_t i) {
    const claims::RegisteredVersion& latest = claims[i].latest();
    try {
      work[i].claim = claims::claim_from_registered(claims[i], latest);
      work[i].jobs = claims::plan_jobs(work[i].claim, latest.version, plan);
      checks[i] = claims::check_agents(latest.agents, work[i].jobs);
    } catch (const InputError& error) {
      if (!lenient) throw;
      problems[i] = error.what();
    }
  });
  PlannedRun planned;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < claims.size(); ++i) {
    const claims::RegisteredClaim& claim = claims[i];
    if (problems[i]) {
      planned.not_planned.emplace_back(claim.id, std::move(*problems[i]));
      continue;
    }
    for (claims::AgentCheck& check : checks[i]) {
      if (check.state == claims::AgentState::kFresh) continue;
      const bool stale = check.stale();
      AgentMismatch mismatch{claim.id, claim.latest().version, work[i].claim.source_path,
                             std::move(check)};
      (stale ? planned.stale_agents : planned.unrecorded_agents).push_back(std::move(mismatch));
    }
    if (kept != i) work[kept] = std::move(work[i]);
    ++kept;
  }
  work.resize(kept);
  planned.work = std::move(work);
  return planned;
}

}  // namespace proofline::orchestrator
