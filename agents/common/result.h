#pragma once
// Building the result document of protocol v1 (agents/PROTOCOL.md §4).
//
// JSON has no NaN: every number passes through number_or_null, so a quantity the
// agent could not define (an IK failure, a 0/0 ratio) is written as null, which
// Proofline reads as undefined (INCONCLUSIVE), never as a value.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace proofline::agents {

struct AgentInfo {
  std::string name;     ///< e.g. "rebuild-mujoco"
  std::string version;  ///< e.g. "1.0.0"
};

/// The agents' version, recorded in every verdict's provenance.
inline constexpr const char* kAgentVersion = "1.0.0";

/// `value` as a JSON number, or null when it is not finite.
nlohmann::json number_or_null(double value);

/// A series {"x_name", "x", "y"}; non-finite y values become null.
/// \pre x.size() == y.size() (std::invalid_argument otherwise).
nlohmann::json series(const std::string& x_name, const std::vector<double>& x,
                      const std::vector<double>& y);

/// A scalar known to ±tolerance: {"value": number or null, "tolerance": tolerance}
/// (agents/PROTOCOL.md §4, "Resolution"): a point located by a search that stops
/// at a stated bracket, so that a rule decided inside it is "decided within resolution".
nlohmann::json scalar_with_tolerance(double value, double tolerance);

/// What an agent computes with (agents/PROTOCOL.md §4, "Computing path"): each field
/// left empty is not declared. `sources` are repository paths of the files whose code
/// produces the reported numbers; `other` names further choices (IK, refinement).
struct ComputingPath {
  std::string engine;
  std::string sampling;
  std::string aggregation;
  std::string mass_law;
  std::string standoff;
  std::vector<std::string> sources;
  std::vector<std::pair<std::string, std::string>> other;

  nlohmann::json to_json() const;
};

/// A check {"name", "passed", "detail"}.
nlohmann::json check(const std::string& name, bool passed, const std::string& detail);

/// What a measurement produced; run_agent adds "protocol" and "agent".
struct Measurement {
  nlohmann::json metrics = nlohmann::json::object();
  nlohmann::json variants = nlohmann::json::array();  ///< left out when empty
  nlohmann::json checks = nlohmann::json::array();
  nlohmann::json notes = nlohmann::json::object();  ///< left out when empty
  /// agent.computing_path of the document; left out when nothing is declared.
  ComputingPath computing_path;
};

/// The complete result document.
nlohmann::json result_document(const AgentInfo& info, const Measurement& measurement);

/// "%.3g"-style text of a number for checks and notes ("1.2e-16").
std::string short_number(double value);

}  // namespace proofline::agents
