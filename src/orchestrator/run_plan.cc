#include "src/orchestrator/run_plan.h"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "models/default_model.h"
#include "src/common/atomic_file.h"
#include "src/common/input_error.h"
#include "src/common/sha256.h"

namespace proofline::orchestrator {
namespace {

namespace fs = std::filesystem;

bool holds_exactly(const std::string& path, const std::string& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  const std::string found((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return found == bytes;
}

}  // namespace

std::string write_default_model(const std::string& directory) {
  const std::string& xml = models::default_model_xml();
  const fs::path name = models::default_model_name();
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) throw_os_error(directory + ": cannot create the run directory", error.value());
  const fs::path path =
      fs::absolute(directory, error) /
      (name.stem().string() + "-" + sha256_hex(xml).substr(0, 16) + name.extension().string());
  if (!holds_exactly(path.string(), xml)) write_file_atomically(path.string(), xml);
  return path.string();
}

claims::PlanOptions plan_options_for_run(const std::string& run_directory) {
  claims::PlanOptions plan;
  plan.default_model_path = write_default_model(run_directory);
  plan.default_model_sha256 = sha256_hex(models::default_model_xml());
  return plan;
}

PlannedRun plan_registered_claims(const std::vector<claims::RegisteredClaim>& claims,
                                  const std::string& run_directory, bool lenient) {
  claims::PlanOptions plan = plan_options_for_run(run_directory);
  plan.tolerate_missing = lenient;
  PlannedRun planned;
  for (const claims::RegisteredClaim& claim : claims) {
    const claims::RegisteredVersion& latest = claim.latest();
    try {
      ClaimJobs jobs{claims::claim_from_registered(claim, latest), {}};
      jobs.jobs = claims::plan_jobs(jobs.claim, latest.version, plan);
      planned.work.push_back(std::move(jobs));
    } catch (const InputError& error) {
      if (!lenient) throw;
      planned.not_planned.emplace_back(claim.id, error.what());
    }
  }
  return planned;
}

}  // namespace proofline::orchestrator
