#pragma once
// Validation of an agent's result document, protocol v1 (agents/PROTOCOL.md is
// the normative text).
//
// A result document is one JSON object printed on stdout:
//   {"protocol": 1, "agent": {"name": "toy", "version": "1",
//                             "computing_path": {...}},                 (optional)
//    "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5],
//                      "resolution": {"x": 0.05, "y": 1e-9}},           (optional)
//                "peak": {"value": 1.31, "tolerance": 1e-4}},            (or a number)
//    "variants": [{"label": ..., "params": {...}, "metrics": {...}}],   (optional)
//    "checks": [{"name": ..., "passed": true, "detail": "..."}],        (optional)
//    "notes": anything}                                                 (optional)
// Unknown keys are errors (a misspelt "check" must not silently drop a failed check).
// JSON has no NaN: an agent writes null for an undefined number, and it becomes NaN
// here so that the rule calls it undefined (INCONCLUSIVE, never CONFIRMED).

#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "src/claims/plan.h"  // kProtocolVersion: the major version this build reads
#include "src/claims/verdict_record.h"
#include "src/rules/rule.h"

namespace proofline::orchestrator {

/// A result document that breaks the protocol. what() is one line, e.g.
/// "agent stdout: $.metrics.y.x: expected an array of numbers, found a string".
class ProtocolError : public std::runtime_error {
 public:
  explicit ProtocolError(const std::string& message) : std::runtime_error(message) {}
};

/// A metric's stated resolution (PROTOCOL §4 "Resolution"): how far the reported
/// value may be from the quantity it measures. Zero: none stated.
struct MetricResolution {
  double value = 0.0;  ///< a scalar's tolerance, or a series' y resolution
  double x = 0.0;      ///< a series only: the resolution of a position along x
};

/// Metrics as reported (JSON, for the record) and as the rule sees them.
struct ReportedMetrics {
  nlohmann::json json = nlohmann::json::object();
  /// Scalars (null → NaN) and series (null y values → NaN). A series reported as
  /// null is left out, so the rule finds it missing, hence undefined.
  rules::MetricSet values;
  /// Declared metrics that were not reported (the rule calls them undefined when
  /// it uses them; the judge names them in the reason).
  std::vector<std::string> missing;
  /// Declared metrics reported with a non-zero resolution, by name.
  std::map<std::string, MetricResolution> resolution;
};

struct ReportedVariant {
  std::string label;
  nlohmann::json params = nlohmann::json::object();
  ReportedMetrics metrics;
};

struct ResultDocument {
  int protocol = claims::kProtocolVersion;
  std::string agent_name;
  std::string agent_version;
  /// The agent's declared computing path (PROTOCOL §4 "Computing path"), validated;
  /// null when it declares none.
  nlohmann::json computing_path = nullptr;
  ReportedMetrics metrics;
  std::vector<ReportedVariant> variants;
  std::vector<claims::CheckRecord> checks;
  nlohmann::json notes = nullptr;
};

/// Parses and validates stdout text against protocol v1 and the claim's declared
/// metrics. A metric reported with the other kind than declared (a number for a
/// series) is a ProtocolError; an undeclared metric is kept in the JSON but not
/// given to the rule. `origin` prefixes every message.
/// Throws ProtocolError for an empty text, a JSON syntax error (with line:column),
/// a newer protocol and every schema violation (with the JSON path).
ResultDocument parse_result_document(std::string_view text,
                                     const rules::MetricDeclarations& declared,
                                     const std::string& origin = "agent stdout");

/// The same on a parsed document.
ResultDocument result_from_json(const nlohmann::json& document,
                                const rules::MetricDeclarations& declared,
                                const std::string& origin = "agent stdout");

}  // namespace proofline::orchestrator
