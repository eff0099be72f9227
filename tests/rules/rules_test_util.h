#pragma once
// Helpers shared by the rule-language tests: evaluate one expression text
// against metrics, going through the same parse → check → evaluate path as Rule.

#include <string>

#include "src/rules/evaluator.h"
#include "src/rules/parser.h"
#include "src/rules/rule.h"
#include "src/rules/type_check.h"

namespace proofline::rules::testing {

inline MetricDeclarations declarations_of(const MetricSet& metrics) {
  MetricDeclarations declarations;
  for (const auto& [name, value] : metrics) {
    declarations[name] =
        std::holds_alternative<Series>(value) ? MetricKind::kSeries : MetricKind::kScalar;
  }
  return declarations;
}

/// Parses, checks and evaluates `text` (any type) with the metrics declared by
/// their own kinds. Throws RuleError like Rule::compile.
inline Value evaluate_text(const std::string& text, const MetricSet& metrics = {}) {
  const MetricDeclarations declarations = declarations_of(metrics);
  Expression expression = parse(text, "test");
  Scope scope;
  scope.metrics = &declarations;
  check(expression, scope);
  return evaluate(expression, Environment{&metrics, nullptr});
}

inline Series series(std::vector<double> x, std::vector<double> y, std::string x_name = "alpha") {
  return Series{std::move(x_name), std::move(x), std::move(y)};
}

/// The RuleError message for `text`, or "" when it compiles.
inline std::string error_of(const std::string& text, const MetricDeclarations& declarations = {},
                            std::vector<std::pair<std::string, Type>> lets = {}) {
  try {
    Expression expression = parse(text, "rule.confirmed");
    Scope scope;
    scope.metrics = &declarations;
    scope.lets = std::move(lets);
    check(expression, scope);
  } catch (const RuleError& error) {
    return error.what();
  }
  return "";
}

}  // namespace proofline::rules::testing
