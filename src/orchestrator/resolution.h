#pragma once
// Decided within resolution (docs/design.md §5, agents/PROTOCOL.md §4 "Resolution").
//
// An agent may state how well it knows a metric: a scalar's tolerance, a series'
// resolution along x (where a located point may lie) and in y. A decisive verdict
// that another value within those bounds would change is not evidence either way:
// the margin it was decided by is smaller than what the agent can resolve. This
// check moves every stated resolution to its bounds and evaluates the frozen rule
// (and a skeptic's refutes_if) again.

#include <optional>
#include <string>

#include "src/orchestrator/protocol.h"
#include "src/rules/rule.h"

namespace proofline::orchestrator {

/// How many toleranced quantities are combined exhaustively (3^8 = 6561 rule
/// evaluations); beyond that each is moved alone, then all together each way.
inline constexpr int kExhaustiveResolutionQuantities = 8;

/// A perturbation within the stated resolutions that changes an outcome.
struct ResolutionFlip {
  /// "peak_alpha + 0.0001 (tolerance); standoff_sin_theta3.x − 0.05 (x resolution)"
  std::string perturbation;
  /// What the rule gives there: "INCONCLUSIVE (neither branch holds)", or for a
  /// condition "false" / "undefined (...)".
  std::string outcome;
};

/// A perturbation of `metrics` within their stated resolutions under which `rule`
/// decides otherwise than `nominal`; empty when there is none (or none is stated).
std::optional<ResolutionFlip> rule_flip_within_resolution(const rules::Rule& rule,
                                                          const ReportedMetrics& metrics,
                                                          rules::Decision nominal);

/// The same for a condition (a skeptic's refutes_if) that holds on `metrics`: a
/// perturbation under which it does not hold (false or undefined).
std::optional<ResolutionFlip> condition_flip_within_resolution(const rules::Rule& rule,
                                                               const rules::Condition& condition,
                                                               const ReportedMetrics& metrics);

}  // namespace proofline::orchestrator
