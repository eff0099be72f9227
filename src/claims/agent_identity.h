#pragma once
// The identity of each agent of a claim, recorded when the claim is registered or
// amended, and the comparison of that record with what the agent resolves to now.
//
// An agent's identity is the SHA-256 of its executable's bytes plus, for an agent
// named by a path, the real path it resolved to (symlinks resolved, so a retargeted
// link or a moved checkout is a different path). A built agent found by name
// ("rebuild-linear") is identified by its name and hash only: its directory differs
// per checkout and build tree, and the bytes are what matter. For a script the bytes
// are the script's; an interpreter or a shared library it loads is not covered.
//
// A claim whose agent resolves to another identity than the recorded one has a
// STALE agent: moved (another path, path agents only), changed (another hash) or
// missing (it cannot be resolved). A version registered before identities were
// recorded has none: its agents are "identity not recorded", never taken as fresh.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/claims/plan.h"

namespace proofline::claims {

struct AgentIdentity {
  std::string at;        // the agent's JSON path in the claim: "$.rebuilds[0].agent"
  std::string agent;     // as written in the claim: "./toy-agent.sh" or "rebuild-linear"
  bool by_name = false;  // a built agent found by name: its path is not part of its identity
  std::string path;      // the real absolute path it resolved to
  std::string sha256;    // hex SHA-256 of the executable's bytes

  /// "/abs/toy-agent.sh sha256 0123456789ab" or
  /// "built agent rebuild-linear sha256 0123456789ab (at /abs/bin/rebuild-linear)".
  std::string describe() const;
};

/// Same identity: same kind and hash, and for a path agent the same path.
bool same_identity(const AgentIdentity& a, const AgentIdentity& b);

/// The identity of a planned job's agent (the real path of Job::executable and
/// Job::agent_sha256); nothing when the job could not resolve or hash its agent.
std::optional<AgentIdentity> identity_of(const Job& job);

/// The identities of every job that resolved, in roster order (rebuilds, skeptics).
std::vector<AgentIdentity> identities_of(const std::vector<Job>& jobs);

/// The identities of `claim`'s agents as they resolve now, beside the running
/// program or on $PROOFLINE_AGENT_PATH (agent_locator.h); an agent that cannot be
/// resolved has none.
std::vector<AgentIdentity> resolve_identities(const Claim& claim);

/// The "agents" array of a registration payload, and back. Throws
/// nlohmann::json::exception for a malformed element.
nlohmann::json identities_json(const std::vector<AgentIdentity>& identities);
std::vector<AgentIdentity> identities_from_json(const nlohmann::json& array);

/// The two lists record the same identity for every agent of either.
bool same_identities(const std::vector<AgentIdentity>& a, const std::vector<AgentIdentity>& b);

enum class AgentState { kFresh, kNotRecorded, kMoved, kChanged, kMissing };
/// "fresh", "identity not recorded", "moved", "changed", "missing".
const char* to_string(AgentState state);

/// One agent's recorded identity compared with its current resolution.
struct AgentCheck {
  std::string at;     // "$.rebuilds[0].agent"
  std::string label;  // "rebuilds[0]"
  std::string agent;  // as written in the claim
  AgentState state = AgentState::kNotRecorded;
  std::optional<AgentIdentity> registered;  // none: not recorded
  std::optional<AgentIdentity> current;     // none: missing
  std::string problem;                      // why it is missing now

  /// Moved, changed or missing: `run` refuses to launch it.
  bool stale() const;
  /// The current identity described, or "nothing (PROBLEM)" when it is missing.
  std::string found() const;
  /// "registered /abs/a.sh sha256 0123456789ab, found /abs/a.sh sha256 fedcba987654",
  /// "registered ..., found nothing (PROBLEM)" or "identity not recorded at registration, found
  /// ...".
  std::string comparison() const;
  /// {"at","agent","state","stale","registered":{...}|null,"current":{...}|null[,"problem"]}.
  nlohmann::json to_json() const;
};

/// Compares each planned job with the identity recorded for its agent (matched by
/// JSON path). `registered` is empty for a version recorded without identities.
std::vector<AgentCheck> check_agents(const std::optional<std::vector<AgentIdentity>>& registered,
                                     const std::vector<Job>& planned);

}  // namespace proofline::claims
