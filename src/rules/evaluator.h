#pragma once
// Total evaluation of a checked expression over a metric set. Nothing throws:
// NaN, a missing metric, a wrong type at run time, division by zero or an empty
// series gives an undefined Value whose reason names the metric or quotes the
// sub-expression ("first(y): series y is empty").

#include <string>
#include <utility>
#include <vector>

#include "src/rules/expression.h"

namespace proofline::rules {

/// Lets already computed, in definition order.
using LetValues = std::vector<std::pair<std::string, Value>>;

struct Environment {
  const MetricSet* metrics = nullptr;
  const LetValues* lets = nullptr;
};

/// Evaluates a checked expression. `&&` and `||` use three-valued logic where the
/// answer is determined: false && undefined = false, true || undefined = true.
Value evaluate(const Expression& expression, const Environment& environment);

/// The value of a metric as the rule sees it: undefined when it is missing, of
/// another kind than declared, not finite, or (a series) has x and y of different
/// lengths or an x that is not strictly increasing.
Value fetch_metric(const MetricSet& metrics, const std::string& name, MetricKind kind);

}  // namespace proofline::rules
