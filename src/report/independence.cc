#include "src/report/independence.h"

#include <algorithm>
#include <set>

namespace proofline::report {
namespace {

using nlohmann::json;

// The declared computing path's scalar dimensions, in the order the report shows them.
const std::vector<std::string> kDimensions = {"engine", "sampling", "aggregation", "mass_law",
                                              "standoff"};

std::string label_of(const JobStatus& job) {
  return "rebuilds[" + std::to_string(job.roster_index) + "] (" + job.agent + ")";
}

std::string short_hash(const std::string& hash) {
  return hash.empty() ? std::string("(none)") : hash.substr(0, 12);
}

Aspect compare(const std::string& name, const std::string* a, const std::string* b) {
  Aspect aspect{name, Sharing::kUndeclared, ""};
  if (!a || !b || a->empty() || b->empty()) {
    aspect.detail =
        (a && !a->empty() ? *a : "—") + std::string(" / ") + (b && !b->empty() ? *b : "—");
    return aspect;
  }
  aspect.sharing = *a == *b ? Sharing::kShared : Sharing::kDifferent;
  aspect.detail = *a == *b ? *a : *a + " / " + *b;
  return aspect;
}

const std::string* text_at(const json& path, const std::string& key) {
  if (!path.is_object()) return nullptr;
  const auto it = path.find(key);
  return it != path.end() && it->is_string() ? it->get_ptr<const std::string*>() : nullptr;
}

std::set<std::string> sources_of(const json& path) {
  std::set<std::string> sources;
  if (path.is_object() && path.contains("sources") && path["sources"].is_array()) {
    for (const json& file : path["sources"]) {
      if (file.is_string()) sources.insert(file.get<std::string>());
    }
  }
  return sources;
}

Aspect compare_sources(const json& a, const json& b) {
  Aspect aspect{"sources", Sharing::kUndeclared, "—"};
  const bool a_has = a.is_object() && a.contains("sources");
  const bool b_has = b.is_object() && b.contains("sources");
  if (!a_has || !b_has) return aspect;
  const std::set<std::string> first = sources_of(a), second = sources_of(b);
  std::vector<std::string> shared;
  std::set_intersection(first.begin(), first.end(), second.begin(), second.end(),
                        std::back_inserter(shared));
  std::set<std::string> all = first;
  all.insert(second.begin(), second.end());
  aspect.sharing = first == second ? Sharing::kShared : Sharing::kDifferent;
  if (first == second) {
    aspect.detail = "the same " + std::to_string(first.size()) + " files";
  } else if (shared.empty()) {
    aspect.detail = "none of " + std::to_string(all.size()) + " shared";
  } else {
    aspect.detail =
        std::to_string(shared.size()) + " of " + std::to_string(all.size()) + " shared:";
    for (std::size_t i = 0; i < shared.size(); ++i) aspect.detail += (i ? ", " : " ") + shared[i];
  }
  return aspect;
}

// The job params (study and agent params merged): the same, or the keys that differ.
Aspect compare_params(const json& a, const json& b) {
  if (a == b) return {"params", Sharing::kShared, a.dump()};
  std::set<std::string> keys;
  for (const json* params : {&a, &b}) {
    if (!params->is_object()) continue;
    for (const auto& item : params->items()) keys.insert(item.key());
  }
  std::string differing;
  for (const std::string& key : keys) {
    if (a.value(key, json()) != b.value(key, json())) {
      differing += (differing.empty() ? "" : ", ") + key + " " + a.value(key, json()).dump() +
                   " / " + b.value(key, json()).dump();
    }
  }
  return {"params", Sharing::kDifferent,
          differing.empty() ? a.dump() + " / " + b.dump() : differing};
}

RebuildPair pair_of(const JobStatus& a, const JobStatus& b) {
  RebuildPair pair;
  pair.first = label_of(a);
  pair.second = label_of(b);
  const claims::Provenance& pa = a.verdict->record.provenance;
  const claims::Provenance& pb = b.verdict->record.provenance;
  const std::string ea = short_hash(pa.agent_sha256), eb = short_hash(pb.agent_sha256);
  const std::string ma = short_hash(pa.model_sha256), mb = short_hash(pb.model_sha256);
  pair.aspects.push_back(compare("executable", &ea, &eb));
  pair.aspects.push_back(compare("model", &ma, &mb));
  pair.aspects.push_back(compare_params(a.verdict->record.params, b.verdict->record.params));
  const json& ca = pa.computing_path;
  const json& cb = pb.computing_path;
  for (const std::string& key : kDimensions) {
    pair.aspects.push_back(compare(key, text_at(ca, key), text_at(cb, key)));
  }
  pair.aspects.push_back(compare_sources(ca, cb));
  std::set<std::string> others;
  for (const json* path : {&ca, &cb}) {
    if (path->is_object() && path->contains("other") && (*path)["other"].is_object()) {
      for (const auto& item : (*path)["other"].items()) others.insert(item.key());
    }
  }
  for (const std::string& key : others) {
    const std::string* x = ca.contains("other") ? text_at(ca["other"], key) : nullptr;
    const std::string* y = cb.contains("other") ? text_at(cb["other"], key) : nullptr;
    pair.aspects.push_back(compare("other." + key, x, y));
  }

  const bool same_model = pa.model_sha256 == pb.model_sha256;
  const bool a_declares = ca.is_object(), b_declares = cb.is_object();
  if (a_declares && b_declares) {
    pair.label_only = same_model && ca == cb;
  } else if (!a_declares && !b_declares) {
    // One executable can run different paths by its params (ffsm-study's "engine"):
    // only the same params make it the same computation.
    pair.label_only = same_model && !pa.agent_sha256.empty() &&
                      pa.agent_sha256 == pb.agent_sha256 &&
                      a.verdict->record.params == b.verdict->record.params;
  }
  return pair;
}

}  // namespace

const char* to_string(Sharing sharing) {
  switch (sharing) {
    case Sharing::kShared:
      return "shared";
    case Sharing::kDifferent:
      return "different";
    case Sharing::kUndeclared:
      return "not declared";
  }
  return "";
}

Independence independence_of(const std::vector<JobStatus>& jobs) {
  std::vector<const JobStatus*> rebuilds;
  for (const JobStatus& job : jobs) {
    if (job.role == claims::Role::kRebuild && job.verdict) rebuilds.push_back(&job);
  }
  Independence independence;
  for (std::size_t i = 0; i < rebuilds.size(); ++i) {
    for (std::size_t j = i + 1; j < rebuilds.size(); ++j) {
      RebuildPair pair = pair_of(*rebuilds[i], *rebuilds[j]);
      if (pair.label_only) {
        const bool declared = rebuilds[i]->verdict->record.provenance.computing_path.is_object();
        independence.warnings.push_back(
            pair.first + " and " + pair.second + " share everything but a label (" +
            (declared ? "the same declared computing path on the same model"
                      : "the same executable on the same model, no computing path declared") +
            "): they count as two rebuilds but are one measurement");
      }
      independence.pairs.push_back(std::move(pair));
    }
  }
  return independence;
}

json independence_json(const Independence& independence) {
  json pairs = json::array();
  for (const RebuildPair& pair : independence.pairs) {
    json aspects = json::array();
    for (const Aspect& aspect : pair.aspects) {
      aspects.push_back({{"name", aspect.name},
                         {"sharing", to_string(aspect.sharing)},
                         {"detail", aspect.detail}});
    }
    pairs.push_back({{"first", pair.first},
                     {"second", pair.second},
                     {"label_only", pair.label_only},
                     {"aspects", aspects}});
  }
  return {{"warning", !independence.warnings.empty()},
          {"warnings", independence.warnings},
          {"pairs", pairs}};
}

}  // namespace proofline::report
