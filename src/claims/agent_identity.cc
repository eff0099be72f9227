#include "src/claims/agent_identity.h"

#include <filesystem>

namespace proofline::claims {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string short_hash(const std::string& hash) { return hash.substr(0, 12); }

std::string real_path(const std::string& path) {
  std::error_code error;
  const fs::path real = fs::canonical(path, error);
  return error ? path : real.string();
}

json identity_json(const AgentIdentity& identity) {
  return {{"at", identity.at},
          {"agent", identity.agent},
          {"found_by", identity.by_name ? "name" : "path"},
          {"path", identity.path},
          {"sha256", identity.sha256}};
}

}  // namespace

std::string AgentIdentity::describe() const {
  if (by_name)
    return "built agent " + agent + " sha256 " + short_hash(sha256) + " (at " + path + ")";
  return path + " sha256 " + short_hash(sha256);
}

bool same_identity(const AgentIdentity& a, const AgentIdentity& b) {
  return a.by_name == b.by_name && a.sha256 == b.sha256 && (a.by_name || a.path == b.path);
}

std::optional<AgentIdentity> identity_of(const Job& job) {
  if (job.executable.empty() || job.agent_sha256.empty()) return std::nullopt;
  AgentIdentity identity;
  identity.at = "$." + job.roster_label() + ".agent";
  identity.agent = job.agent.agent;
  identity.by_name = job.agent.path.empty();
  identity.path = job.agent_real_path.empty() ? real_path(job.executable) : job.agent_real_path;
  identity.sha256 = job.agent_sha256;
  return identity;
}

std::vector<AgentIdentity> identities_of(const std::vector<Job>& jobs) {
  std::vector<AgentIdentity> identities;
  for (const Job& job : jobs) {
    if (auto identity = identity_of(job)) identities.push_back(std::move(*identity));
  }
  return identities;
}

std::vector<AgentIdentity> resolve_identities(const Claim& claim) {
  PlanOptions options = embedded_model_options();
  options.tolerate_missing = true;
  return identities_of(plan_jobs(claim, 1, options));
}

json identities_json(const std::vector<AgentIdentity>& identities) {
  json array = json::array();
  for (const AgentIdentity& identity : identities) array.push_back(identity_json(identity));
  return array;
}

std::vector<AgentIdentity> identities_from_json(const json& array) {
  std::vector<AgentIdentity> identities;
  // get_ref throws type_error unless it is an array.
  for (const json& element : array.get_ref<const json::array_t&>()) {
    AgentIdentity identity;
    identity.at = element.at("at").get<std::string>();
    identity.agent = element.at("agent").get<std::string>();
    identity.by_name = element.at("found_by").get<std::string>() == "name";
    identity.path = element.at("path").get<std::string>();
    identity.sha256 = element.at("sha256").get<std::string>();
    identities.push_back(std::move(identity));
  }
  return identities;
}

bool same_identities(const std::vector<AgentIdentity>& a, const std::vector<AgentIdentity>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].at != b[i].at || a[i].agent != b[i].agent || !same_identity(a[i], b[i])) return false;
  }
  return true;
}

const char* to_string(AgentState state) {
  switch (state) {
    case AgentState::kFresh:
      return "fresh";
    case AgentState::kNotRecorded:
      return "identity not recorded";
    case AgentState::kMoved:
      return "moved";
    case AgentState::kChanged:
      return "changed";
    case AgentState::kMissing:
      return "missing";
  }
  return "";
}

bool AgentCheck::stale() const {
  return state == AgentState::kMoved || state == AgentState::kChanged ||
         state == AgentState::kMissing;
}

std::string AgentCheck::found() const {
  if (current) return current->describe();
  return "nothing" + (problem.empty() ? std::string() : " (" + problem + ")");
}

std::string AgentCheck::comparison() const {
  if (!registered) return "identity not recorded at registration, found " + found();
  return "registered " + registered->describe() + ", found " + found();
}

json AgentCheck::to_json() const {
  json out = {{"at", at},
              {"agent", agent},
              {"state", claims::to_string(state)},
              {"stale", stale()},
              {"registered", registered ? identity_json(*registered) : json(nullptr)},
              {"current", current ? identity_json(*current) : json(nullptr)}};
  if (!problem.empty()) out["problem"] = problem;
  return out;
}

std::vector<AgentCheck> check_agents(const std::optional<std::vector<AgentIdentity>>& registered,
                                     const std::vector<Job>& planned) {
  std::vector<AgentCheck> checks;
  for (const Job& job : planned) {
    AgentCheck check;
    check.label = job.roster_label();
    check.at = "$." + check.label + ".agent";
    check.agent = job.agent.agent;
    check.current = identity_of(job);
    if (!check.current) check.problem = job.problem;
    if (registered) {
      for (const AgentIdentity& identity : *registered) {
        if (identity.at == check.at && identity.agent == check.agent) check.registered = identity;
      }
    }
    if (!check.registered) {
      check.state = AgentState::kNotRecorded;
    } else if (!check.current) {
      check.state = AgentState::kMissing;
    } else if (check.registered->sha256 != check.current->sha256 ||
               check.registered->by_name != check.current->by_name) {
      check.state = AgentState::kChanged;
    } else if (!check.current->by_name && check.registered->path != check.current->path) {
      check.state = AgentState::kMoved;
    } else {
      check.state = AgentState::kFresh;
    }
    checks.push_back(std::move(check));
  }
  return checks;
}

}  // namespace proofline::claims
