#pragma once
// Explaining an evaluation: the comparisons of an expression with both sides
// evaluated, and the metric names an expression reads. Used by Rule::comparisons
// and Rule::metrics_used; a report shows them, the verdict never depends on them.

#include <set>
#include <string>
#include <vector>

#include "src/rules/evaluator.h"
#include "src/rules/expression.h"

namespace proofline::rules {

/// Appends every comparison node of `expression` (source order, outermost first)
/// with its sides evaluated in `environment`, tagged with `branch`.
void collect_comparisons(const Expression& expression, const std::string& branch,
                         const Environment& environment, std::vector<Comparison>* out);

/// Adds the names of the metrics `expression` reads directly (not through lets).
void collect_metric_names(const Expression& expression, std::set<std::string>* out);

/// Adds the let names `expression` reads.
void collect_let_names(const Expression& expression, std::set<std::string>* out);

}  // namespace proofline::rules
