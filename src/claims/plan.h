#pragma once
// Job planning: claim × roster (rebuilds, then skeptics) → jobs (docs/design.md §1).
//
// A Job carries everything that determines its result, so two jobs with the same
// inputs_key are the same measurement and a verdict already recorded under that
// key need not be computed again. Planning reads files (agent binaries, models)
// only to hash them (file_sha256, once per file and process); it runs nothing.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/claims/claim.h"

namespace proofline::claims {

/// The version of the job and result documents (agents/PROTOCOL.md).
inline constexpr int kProtocolVersion = 1;

struct Job {
  std::string claim_id;
  std::string claim_hash;
  int claim_version = 1;
  Role role = Role::kRebuild;
  int roster_index = 0;      // position in the claim's rebuilds or skeptics
  AgentSpec agent;           // as the claim names it
  std::string executable;    // absolute path of the agent binary
  std::string agent_sha256;  // hex SHA-256 of the binary's bytes
  /// `executable` with every symbolic link resolved, when planning resolved it
  /// (PlanOptions::agent_lookups); empty otherwise (identity_of resolves it then).
  std::string agent_real_path;
  /// claim.study with the agent's params laid over it key by key (the agent wins).
  nlohmann::json params = nlohmann::json::object();
  std::string model_path;  // absolute; params["model"] or the default model
  std::string model_sha256;
  /// Deterministic: derived from the claim hash, role, roster index and params, so
  /// a rebuilt agent binary gets the same seed. In [0, 2^32).
  std::uint32_t seed = 0;
  /// The commit of the git repository holding the claim file ("" outside one): the
  /// user's own code, recorded beside Proofline's commit in the provenance.
  std::string claim_commit;
  /// The declared extra inputs (claim and agent "inputs"): {pattern: {file: sha256}},
  /// files relative to the claim's directory; null when none is declared.
  nlohmann::json extra_inputs;
  /// The directory extra_inputs' files are relative to (absolute): the confined
  /// agent is shown those files there, read-only.
  std::string inputs_base;
  /// Hex SHA-256 of canonical JSON {claim_hash, agent_sha256, model_sha256, params,
  /// role, roster_index} plus extra_inputs when declared; also the job id.
  std::string inputs_key;
  /// Empty when planned fully; otherwise why the agent or model could not be
  /// hashed (only with PlanOptions::tolerate_missing).
  std::string problem;

  /// "rebuilds[0]" or "skeptics[2]": where the job's agent sits in the claim file.
  std::string roster_label() const;
};

/// One command's look at the agents its plans name (PlanOptions::agent_lookups): each
/// agent is located, hashed and resolved to its real path once, however many claims
/// name it, so planning 10^4 claims that share an agent asks the file system about it
/// once, not 10^4 times. A snapshot of that command: an agent changed while it plans
/// is planned as it was first seen (a run still hashes the bytes it launches and
/// refuses a job whose agent changed since planning). An agent that cannot be found
/// is not remembered: each claim naming it gets its own error. Thread-safe.
class AgentLookups {
 public:
  struct Found {
    std::string executable;
    std::string sha256;
    std::string real_path;
  };
  /// The remembered lookup of `key`, or `look` called once to make it.
  Found find(const std::string& key, const std::function<Found()>& look);

 private:
  std::mutex mutex_;
  std::map<std::string, Found> known_;
};

struct PlanOptions {
  /// The model used when params has no "model": the runner writes the embedded
  /// default model into the run directory and passes that path here.
  std::string default_model_path;
  /// Its SHA-256; computed from default_model_path when empty.
  std::string default_model_sha256;
  /// Where built agents are looked up (agent_locator.h).
  std::vector<std::string> agent_directories;
  bool use_default_agent_directories = true;
  /// When true, a missing agent or model does not throw: the job is returned with
  /// `problem` set and the missing hashes empty (for `proofline status`).
  bool tolerate_missing = false;
  /// When set, agents are looked up once for every plan made with these options
  /// (AgentLookups); empty: each job's agent is looked up on its own.
  std::shared_ptr<AgentLookups> agent_lookups;
};

/// The hex SHA-256 of the file at `path` (as sha256_file_hex, which names the
/// error), remembered for the rest of the process while the file's (device, inode,
/// size, mtime, ctime) stay as they were: planning hashes an agent, model or
/// declared input that many jobs share once, not once per job. The change time is
/// in the key because no user can set it back, so bytes swapped with the size and
/// mtime restored (`touch -r`) are hashed again; a file changed less than a second
/// before it was hashed, or while it was read, is not remembered (a second write
/// within one tick of the file system's clock could leave every field as it was).
/// The cache is per process by design, never a file another process could write:
/// it can only make planning cheaper, never make a changed file look unchanged to
/// another command. A real run still hashes the bytes it launches (the local
/// executor's sealed agents, proofline-confine --sha256) and refuses a job whose
/// agent or model changed since planning.
std::string file_sha256(const std::string& path);

/// The SHA-256 (hex) of the embedded default model (src/models/default_model.h), computed
/// once per process.
const std::string& embedded_model_sha256();

/// Options that plan against the embedded default model without writing it anywhere
/// (the registration check, agent identities): its path is a label, its hash real.
PlanOptions embedded_model_options();

/// The jobs of one claim version: every rebuild, then every skeptic, in roster order.
/// Throws InputError naming the claim file and JSON path when an agent or model
/// cannot be found (unless options.tolerate_missing).
std::vector<Job> plan_jobs(const Claim& claim, int claim_version, const PlanOptions& options);

/// The protocol-v1 job document given to the agent (`AGENT --job JOB.json`):
/// {"protocol":1, "job_id", "claim_id", "claim_hash", "claim_version", "role",
///  "roster_index", "params", "model_path", "model_sha256", "seed"}.
nlohmann::json job_document(const Job& job);

}  // namespace proofline::claims
