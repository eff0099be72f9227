#include "src/claims/verdict_record.h"

namespace proofline::claims {

Confinement confinement_from_json(const nlohmann::json& json) {
  if (json.is_null()) return std::monostate{};
  if (json.is_string() && json.get<std::string>() == "unconfined") return Unconfined{};
  if (json.is_object()) return SandboxDescription{json};
  throw nlohmann::json::type_error::create(
      302, "expected null, \"unconfined\" or a sandbox description object, found " + json.dump(),
      &json);
}

namespace {

using nlohmann::json;

// One field as NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT reads it, into a
// field that holds its default: object.value(key, default), which throws for a
// payload that is not an object and converts the member when there is one. A
// string or a document is moved out of the member; any other type is converted as
// get<T> converts it (the same value, the same exception).
template <typename T>
void read_field(json& object, const char* key, T* field) {
  if (!object.is_object()) {
    *field = object.value(key, *field);  // throws type_error 306, as the macro's value() does
    return;
  }
  const auto member = object.find(key);
  if (member == object.end()) return;
  if constexpr (std::is_same_v<T, json>) {
    *field = std::move(*member);
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (member->is_string()) {
      *field = std::move(member->get_ref<std::string&>());
    } else {
      *field = member->get<std::string>();  // throws type_error 302
    }
  } else {
    *field = member->get<T>();
  }
}

// from_json of Provenance (verdict_record.h's macro), field by field in its order.
void read_provenance(json& object, Provenance* p) {
  read_field(object, "agent_path", &p->agent_path);
  read_field(object, "agent_sha256", &p->agent_sha256);
  read_field(object, "agent_name", &p->agent_name);
  read_field(object, "agent_version", &p->agent_version);
  read_field(object, "model_path", &p->model_path);
  read_field(object, "model_sha256", &p->model_sha256);
  read_field(object, "project_commit", &p->project_commit);
  read_field(object, "claim_commit", &p->claim_commit);
  read_field(object, "host", &p->host);
  read_field(object, "start_time", &p->start_time);
  read_field(object, "end_time", &p->end_time);
  read_field(object, "exit_status", &p->exit_status);
  read_field(object, "stderr_tail", &p->stderr_tail);
  read_field(object, "job_sha256", &p->job_sha256);
  read_field(object, "confinement", &p->confinement);
  read_field(object, "computing_path", &p->computing_path);
}

}  // namespace

VerdictRecord verdict_record_from(json&& payload) {
  VerdictRecord r;
  read_field(payload, "claim_hash", &r.claim_hash);
  read_field(payload, "claim_version", &r.claim_version);
  read_field(payload, "role", &r.role);
  read_field(payload, "roster_index", &r.roster_index);
  read_field(payload, "agent", &r.agent);
  read_field(payload, "params", &r.params);
  read_field(payload, "inputs_key", &r.inputs_key);
  read_field(payload, "verdict", &r.verdict);
  read_field(payload, "reason", &r.reason);
  read_field(payload, "lets", &r.lets);
  read_field(payload, "metrics", &r.metrics);
  read_field(payload, "variants", &r.variants);
  read_field(payload, "checks", &r.checks);
  read_field(payload, "refutes_if", &r.refutes_if);
  read_field(payload, "within_resolution", &r.within_resolution);
  read_field(payload, "refutes_if_within_resolution", &r.refutes_if_within_resolution);
  read_field(payload, "notes", &r.notes);
  // The provenance as value("provenance", default) reads it: a member is converted
  // whole (its own fields, moved), none leaves the default.
  if (!payload.is_object()) {
    r.provenance = payload.value("provenance", r.provenance);
  } else if (const auto member = payload.find("provenance"); member != payload.end()) {
    Provenance provenance;
    read_provenance(*member, &provenance);
    r.provenance = std::move(provenance);
  }
  read_field(payload, "rerun_of", &r.rerun_of);
  return r;
}

nlohmann::json confinement_json(const Confinement& confinement) {
  if (std::holds_alternative<Unconfined>(confinement)) return "unconfined";
  if (const auto* sandbox = std::get_if<SandboxDescription>(&confinement)) {
    return sandbox->description;
  }
  return nullptr;
}

}  // namespace proofline::claims
