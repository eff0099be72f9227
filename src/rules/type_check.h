#pragma once
// The type checker run at registration: every name is a let or a declared metric,
// every function exists with the right arity, and the types fit (series vs scalar
// vs boolean), so that a typo is caught before any agent runs.

#include <string>
#include <utility>
#include <vector>

#include "src/rules/expression.h"

namespace proofline::rules {

/// The names an expression may refer to.
struct Scope {
  const MetricDeclarations* metrics = nullptr;
  /// Lets defined before the expression, with their types (kAny when unknown).
  std::vector<std::pair<std::string, Type>> lets;
};

/// Resolves names and functions and annotates every node with its type. Returns
/// the type of the whole expression. Throws RuleError(where, column, message) at
/// the first problem, e.g. "unknown name 'sigma_gama' (metrics: ..., lets: ...)",
/// "max expects 1 argument, got 2", "first expects a series as argument 1, found
/// a scalar".
Type check(Expression& expression, const Scope& scope);

/// Throws RuleError at column 1 unless `type` is kBoolean or kAny:
/// "expected a boolean expression, found a scalar".
void require_boolean(const Expression& expression, Type type);

}  // namespace proofline::rules
