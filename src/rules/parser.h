#pragma once
// Recursive-descent parser of the rule language (grammar in src/rules/README.md).

#include <string>

#include "src/rules/expression.h"

namespace proofline::rules {

/// Parses one expression. The result is untyped: run check() before evaluating.
/// Throws RuleError(where, column, "expected ..., found ...") on the first syntax
/// error, or when the tree would be deeper than kMaxDepth.
Expression parse(const std::string& text, const std::string& where);

}  // namespace proofline::rules
