#pragma once
// The verdict algebra of docs/design.md §5: from the verdict records of a claim's jobs to
// the claim's status. A pure function of its arguments: it reads no ledger and no
// file, so `proofline status`, `proofline show` and CLAIMS.md agree by construction.
//
// Per claim, for its latest registered version, the newest verdict of each job
// (role, roster index) counts:
//   INCOMPLETE   a job has no verdict, or its newest verdict is ERROR;
//   CONTESTED    rebuilds reach opposite decisive verdicts (CONFIRMED and BROKEN),
//                a skeptic refutes, or a rebuild's check fails;
//   V            at least `quorum` rebuilds reach the common verdict V
//                (CONFIRMED, BROKEN or INCONCLUSIVE);
//   INCONCLUSIVE otherwise (fewer than quorum rebuilds agree).
// A skeptic refutes when a variant or its top-level metrics reach the decisive
// verdict opposite to the rebuild consensus, when its refutes_if is true on a
// variant or the top level, or when one of its checks fails. INCONCLUSIVE
// variants do not refute.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/claims/agent_identity.h"
#include "src/claims/claim.h"
#include "src/claims/plan.h"
#include "src/claims/verdict_record.h"
#include "src/report/prior_knowledge.h"

namespace proofline::report {

/// One registered claim as the synthesis needs it.
struct ClaimInput {
  claims::Claim claim;  // its latest registered version
  int version = 1;      // that version's number
  /// Hash of the claim file now on disk at claim.source_path; empty when not
  /// checked (e.g. the file is gone).
  std::string disk_hash;
  /// Set when the file on disk exists but is not a valid claim (the message).
  std::string disk_problem;
  /// The jobs the latest version plans to now (plan.h), to detect agents or models
  /// whose hash changed since their verdict. Empty: not checked.
  std::vector<claims::Job> planned;
  /// Compare `planned` with the agent identities recorded for this version
  /// (agent_identity.h): a moved, changed or missing agent makes the claim stale, and
  /// so does an identity that was never recorded. False: not checked.
  bool check_agents = false;
  /// The identities recorded with the version; none when it was recorded without.
  std::optional<std::vector<claims::AgentIdentity>> registered_agents;
  /// When the current decision rule was frozen (prior_knowledge.h); the default, entry
  /// 0, counts every verdict as recorded after it.
  RuleFrozen rule_frozen;
};

/// A verdict entry of the ledger.
struct RecordedVerdict {
  std::string claim_id;  // the entry's claim id
  std::uint64_t seq = 0;
  std::string time;  // the entry's time, UTC
  claims::VerdictRecord record;
};

/// What the synthesis concluded about one job of the latest version.
struct JobStatus {
  claims::Role role = claims::Role::kRebuild;
  int roster_index = 0;
  std::string agent;
  /// The newest verdict of this job for the latest version, if any.
  std::optional<RecordedVerdict> verdict;
  bool refutes = false;                  // skeptics only
  std::vector<std::string> refutations;  // why it refutes
};

struct ClaimStatus {
  std::string id;
  int version = 1;
  claims::ClaimState status = claims::ClaimState::kIncomplete;
  std::vector<std::string> reasons;  // why that status
  struct Rebuilds {
    /// The most common rebuild verdict; empty when no rebuild has a verdict, and on
    /// a tie between CONFIRMED and BROKEN (`split`).
    std::optional<claims::Verdict> verdict;
    bool split = false;
    /// "SPLIT", the verdict's name, or "" when none.
    std::string verdict_name() const;
    int agree = 0;  // rebuilds with that verdict
    int total = 0;  // rebuilds in the roster
  } rebuilds;
  struct Skeptics {
    int refuted = 0;
    int total = 0;
  } skeptics;
  bool stale = false;
  std::vector<std::string> stale_reasons;
  /// Each agent's recorded identity against its current one (when checked), and
  /// whether one of them is moved, changed or missing (`run` refuses such a claim).
  std::vector<claims::AgentCheck> agents;
  bool stale_agent = false;
  /// The claim holds: its status is CONFIRMED.
  bool holds = false;
  /// Every depends_on holds, and so do their ancestors (false on a cycle).
  bool ancestors_hold = true;
  std::vector<std::string> unknown_ancestors;  // depends_on ids never registered
  std::vector<std::string> failing_ancestors;  // depends_on ids that do not hold
  std::vector<JobStatus> jobs;                 // rebuilds then skeptics

  // Shown beside the status, never changing it (docs/design.md §5).
  /// Each claim named in explained_by with its status; none: not registered.
  struct Mechanism {
    std::string id;
    std::optional<claims::ClaimState> status;
  };
  std::vector<Mechanism> mechanism;
  /// "stated mechanism: BROKEN (jvbar-ceiling)"; "" without explained_by.
  std::string mechanism_text() const;
  PriorKnowledgeStatus prior;
  /// The rebuilds whose decisive verdict was decided within resolution, by label.
  std::vector<std::string> within_resolution;
};

/// Statuses of `claims`, in the order given. `verdicts` may hold any claim's
/// records of any version; those of other versions only feed staleness.
std::vector<ClaimStatus> synthesize(const std::vector<ClaimInput>& claims,
                                    const std::vector<RecordedVerdict>& verdicts);
/// The same statuses from verdicts the caller gives up: each job's newest verdict is
/// moved into its JobStatus instead of copied.
std::vector<ClaimStatus> synthesize(const std::vector<ClaimInput>& claims,
                                    std::vector<RecordedVerdict>&& verdicts);

/// The `proofline status --json` element:
/// {"id","status","version","rebuilds":{"verdict","agree","total"},
///  "skeptics":{"refuted","total"},"stale","stale_reasons":[...]}
/// plus "reasons", "ancestors":{"hold","unknown","failing"}, "stale_agent",
/// "agents" (AgentCheck::to_json of each; empty when not checked),
/// "mechanism":[{"id","status"}] (status null: not registered), "mechanism_text",
/// "prior_knowledge" (prior_knowledge_json), "within_resolution":[labels] and
/// "independence" (independence_json of the claim's rebuilds).
nlohmann::json status_json(const ClaimStatus& status);

}  // namespace proofline::report
