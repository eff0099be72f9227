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

/// One planned job whose agent is not what its claim version recorded at registration.
struct AgentMismatch {
  std::string claim_id;
  int claim_version = 1;
  std::string claim_file;    // the registered file, named in the message and the remedy
  claims::AgentCheck check;  // moved, changed, missing, or identity not recorded
  /// One line: "FILE: $.rebuilds[0].agent: expected the agent recorded at registration
  /// of claim "ID" version N (IDENTITY), found IDENTITY (changed); run `proofline
  /// amend FILE --reason TEXT` to re-record it" (for a stale agent), or the note that
  /// its identity was never recorded.
  std::string message() const;
};

struct PlannedRun {
  std::vector<ClaimJobs> work;
  /// Each claim that could not be planned (only when lenient): its id, and why.
  std::vector<std::pair<std::string, std::string>> not_planned;
  /// Jobs whose agent moved, changed or went missing since registration: `run`
  /// refuses to launch them unless told otherwise.
  std::vector<AgentMismatch> stale_agents;
  /// Jobs of versions recorded before agent identities were (older ledgers).
  std::vector<AgentMismatch> unrecorded_agents;
};

/// The one-line refusal of a run with stale agents: the first one's message, the
/// number of others, and how to run anyway (`--allow-stale-agents`).
std::string stale_agents_refusal(const std::vector<AgentMismatch>& stale);

/// Plans the latest version of every claim in `claims`, in order, against the
/// default model in `run_directory`. Lenient: a job whose agent or model is gone is
/// planned with Job::problem set (it becomes an ERROR of its own), and a claim that
/// cannot be planned at all is listed in not_planned; otherwise either throws the
/// InputError that names the claim file and JSON path. Each job's agent is compared
/// with the identity its version recorded (stale_agents, unrecorded_agents); nothing
/// is refused here.
PlannedRun plan_registered_claims(const std::vector<claims::RegisteredClaim>& claims,
                                  const std::string& run_directory, bool lenient);

}  // namespace proofline::orchestrator
