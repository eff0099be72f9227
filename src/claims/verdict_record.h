#pragma once
// The payload of a ledger "verdict" entry: one per job, written only by the
// orchestrator, read by status, show and the report. It records facts (what the
// agent reported and what the frozen rule said of it); the claim-level status is
// computed from these records by the synthesis, never stored.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "src/claims/verdict.h"

namespace proofline::claims {

struct CheckRecord {
  std::string name;
  bool passed = false;
  std::string detail;
};

/// A skeptic's variant, judged by the rule.
struct VariantRecord {
  std::string label;
  nlohmann::json params = nlohmann::json::object();
  nlohmann::json metrics = nlohmann::json::object();  // as reported
  Verdict verdict = Verdict::kInconclusive;           // never ERROR
  std::string reason;
  nlohmann::json lets = nlohmann::json::object();  // scalar lets computed
  /// The skeptic's refutes_if on this variant: true, false, or none (undefined, not
  /// declared, or true only within resolution: then refutes_if_within_resolution
  /// says why). JSON: true, false or null.
  std::optional<bool> refutes_if;
  /// Set when the rule decided CONFIRMED or BROKEN by less than the metrics' stated
  /// resolution, so `verdict` is INCONCLUSIVE: {"decision": the rule's own decision,
  /// "perturbation": the values within resolution that change it, "outcome": what
  /// the rule gives there}. Null otherwise (and in records older than resolutions).
  nlohmann::json within_resolution = nullptr;
  /// Set when refutes_if held but not at every value within resolution:
  /// {"perturbation", "outcome"}; refutes_if is then null.
  nlohmann::json refutes_if_within_resolution = nullptr;
};

/// Ran without confinement (`--unconfined`, the Slurm executor).
struct Unconfined {
  bool operator==(const Unconfined&) const { return true; }
};
/// The sandbox an agent ran in: sandbox::describe(), an object.
struct SandboxDescription {
  nlohmann::json description = nlohmann::json::object();
  bool operator==(const SandboxDescription& other) const {
    return description == other.description;
  }
};
/// Not recorded (records written before confinement existed), unconfined, or confined.
using Confinement = std::variant<std::monostate, Unconfined, SandboxDescription>;

/// The JSON forms of a Confinement: null, "unconfined", or the description object.
/// \throws nlohmann::json::type_error for anything else.
Confinement confinement_from_json(const nlohmann::json& json);
nlohmann::json confinement_json(const Confinement& confinement);

struct Provenance {
  std::string agent_path;
  std::string agent_sha256;
  std::string agent_name;  // as the agent reported it
  std::string agent_version;
  std::string model_path;
  std::string model_sha256;
  std::string project_commit;
  std::string claim_commit;  // the claim file's repository commit; "" outside git
  std::string host;
  std::string start_time;  // UTC ISO 8601
  std::string end_time;
  int exit_status = 0;  // exit code, or 128 + signal number
  std::string stderr_tail;
  /// SHA-256 of the job document exactly as handed to the agent (its own copy).
  std::string job_sha256;
  /// What the agent ran under (JSON: sandbox::describe()'s object, the string
  /// "unconfined", or null in records written before confinement existed).
  Confinement confinement;
  /// What the agent declared it computes with (agents/PROTOCOL.md §4 "Computing
  /// path": engine, sampling, aggregation, mass_law, standoff, sources, other), as
  /// validated; null when it declared none (or in records written before it existed).
  nlohmann::json computing_path = nullptr;
};

struct VerdictRecord {
  std::string claim_hash;
  int claim_version = 1;
  Role role = Role::kRebuild;
  int roster_index = 0;  // position in the claim's rebuilds / skeptics list
  std::string agent;     // as named in the claim file
  nlohmann::json params = nlohmann::json::object();  // study params merged with the agent's
  /// SHA-256 over claim hash, agent binary hash, model hash and params: a rerun
  /// with the same inputs_key is skipped unless forced.
  std::string inputs_key;

  /// Empty only in a record not judged (a job another run is measuring); every
  /// stored record has one.
  std::optional<Verdict> verdict;
  std::string reason;
  nlohmann::json lets = nlohmann::json::object();
  nlohmann::json metrics = nlohmann::json::object();
  std::vector<VariantRecord> variants;
  std::vector<CheckRecord> checks;
  std::optional<bool> refutes_if;  // on the top-level metrics, for skeptics
  /// As VariantRecord::within_resolution and refutes_if_within_resolution, for the
  /// top-level metrics.
  nlohmann::json within_resolution = nullptr;
  nlohmann::json refutes_if_within_resolution = nullptr;
  nlohmann::json notes = nullptr;
  Provenance provenance;
  /// Null for a job's first decisive verdict; for a forced rerun, the ledger entry
  /// of the decisive verdict it repeats. A decisive verdict is unique in the ledger
  /// under (claim version, inputs_key, rerun_of), so two runs cannot record the
  /// same measurement twice (src/claims/verdict_key.h).
  std::optional<std::uint64_t> rerun_of;  // JSON: the entry, or null
};

}  // namespace proofline::claims

namespace nlohmann {
/// Optional values of the record are null in JSON when absent.
template <typename T>
struct adl_serializer<std::optional<T>, std::enable_if_t<std::is_same_v<T, bool> ||
                                                         std::is_same_v<T, std::uint64_t>>> {
  static void to_json(json& out, const std::optional<T>& value) {
    out = value ? json(*value) : json(nullptr);
  }
  static void from_json(const json& in, std::optional<T>& value) {
    if (in.is_null()) {
      value.reset();
    } else {
      value = in.get<T>();
    }
  }
};
template <>
struct adl_serializer<proofline::claims::Confinement> {
  static void to_json(json& out, const proofline::claims::Confinement& value) {
    out = proofline::claims::confinement_json(value);
  }
  static void from_json(const json& in, proofline::claims::Confinement& value) {
    value = proofline::claims::confinement_from_json(in);
  }
};
}  // namespace nlohmann

namespace proofline::claims {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(CheckRecord, name, passed, detail)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(VariantRecord, label, params, metrics, verdict,
                                                reason, lets, refutes_if, within_resolution,
                                                refutes_if_within_resolution)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Provenance, agent_path, agent_sha256, agent_name,
                                                agent_version, model_path, model_sha256,
                                                project_commit, claim_commit, host, start_time,
                                                end_time, exit_status, stderr_tail, job_sha256,
                                                confinement, computing_path)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(VerdictRecord, claim_hash, claim_version, role,
                                                roster_index, agent, params, inputs_key, verdict,
                                                reason, lets, metrics, variants, checks, refutes_if,
                                                within_resolution, refutes_if_within_resolution,
                                                notes, provenance, rerun_of)

}  // namespace proofline::claims

namespace proofline::claims {

/// payload.get<VerdictRecord>(): the same record, or the same exception from the
/// same field, with each string and document moved out of `payload` instead of
/// copied (a reader of 10^4 verdicts otherwise holds every one twice). `payload`
/// is left valid but unspecified.
VerdictRecord verdict_record_from(nlohmann::json&& payload);

}  // namespace proofline::claims
