#include "src/claims/explained_by.h"

#include <set>

#include "src/common/error.h"

namespace proofline::claims {
namespace {

std::string joined(const std::vector<std::string>& ids) {
  std::string out;
  for (const std::string& id : ids) out += (out.empty() ? "" : " -> ") + id;
  return out;
}

// A path from `at` to `target` through `graph`, appended to `path`; false when none.
bool path_to(const std::string& at, const std::string& target, const ExplanationGraph& graph,
             std::set<std::string>& visited, std::vector<std::string>& path) {
  path.push_back(at);
  if (at == target && path.size() > 1) return true;
  if (visited.insert(at).second) {
    if (const auto it = graph.find(at); it != graph.end()) {
      for (const std::string& next : it->second) {
        if (path_to(next, target, graph, visited, path)) return true;
      }
    }
  }
  path.pop_back();
  return false;
}

}  // namespace

std::vector<std::string> explained_by_of(const nlohmann::json& document) {
  std::vector<std::string> ids;
  if (!document.is_object()) return ids;
  const auto it = document.find("explained_by");
  if (it == document.end() || !it->is_array()) return ids;
  for (const nlohmann::json& id : *it) {
    if (id.is_string()) ids.push_back(id.get<std::string>());
  }
  return ids;
}

void check_explained_by(const Claim& claim, const ExplanationGraph& graph) {
  for (std::size_t i = 0; i < claim.explained_by.size(); ++i) {
    const std::string& id = claim.explained_by[i];
    const std::string where = claim.source_path + ": $.explained_by[" + std::to_string(i) + "]: ";
    if (!graph.count(id)) {
      throw InputError(where + "expected the id of a registered claim, found \"" + id +
                       "\", which is not registered (register it first, or in the same "
                       "`proofline register` call)");
    }
    std::set<std::string> visited;
    std::vector<std::string> path{claim.id};
    if (path_to(id, claim.id, graph, visited, path)) {
      throw InputError(where + "expected explanations that do not lead back to \"" + claim.id +
                       "\", found the cycle " + joined(path));
    }
  }
}

}  // namespace proofline::claims
