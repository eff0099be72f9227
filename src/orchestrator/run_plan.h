#pragma once
// Planning a run of registered claims, shared by `proofline run` and `proofline demo`:
// the embedded default model written once into the run directory, and each claim's
// latest version planned into jobs (plan.h).

#include <string>
#include <utility>
#include <vector>

#include "src/claims/claim_registry.h"
#include "src/claims/plan.h"
#include "src/orchestrator/runner.h"

namespace proofline::orchestrator {

/// Writes the embedded default model into `directory` (created if missing) under a
/// name derived from its SHA-256 ("free_flyer_ur3_x118-<16 hex>.xml"), whole and
/// flushed to disk (batch jobs on other hosts read it), unless a file of that name
/// already holds exactly those bytes; returns its absolute path. Throws InputError
/// naming the file when it cannot.
std::string write_default_model(const std::string& directory);

/// claims::PlanOptions whose default model is write_default_model(run_directory).
claims::PlanOptions plan_options_for_run(const std::string& run_directory);

struct PlannedRun {
  std::vector<ClaimJobs> work;
  /// Each claim that could not be planned (only when lenient): its id, and why.
  std::vector<std::pair<std::string, std::string>> not_planned;
};

/// Plans the latest version of every claim in `claims`, in order, against the
/// default model in `run_directory`. Lenient: a job whose agent or model is gone is
/// planned with Job::problem set (it becomes an ERROR of its own), and a claim that
/// cannot be planned at all is listed in not_planned; otherwise either throws the
/// InputError that names the claim file and JSON path.
PlannedRun plan_registered_claims(const std::vector<claims::RegisteredClaim>& claims,
                                  const std::string& run_directory, bool lenient);

}  // namespace proofline::orchestrator
