#pragma once
// The built-in functions of the rule language. Each one is total: it returns an
// undefined Value with a reason ("series y is empty") instead of failing. The
// evaluator prefixes that reason with the call as written ("first(y): ...").

#include <string_view>
#include <vector>

#include "src/rules/value.h"

namespace proofline::rules {

/// What a parameter accepts.
enum class ParamType { kSeries, kScalar, kNumeric /* a scalar or a series */ };

/// How the result type follows from the arguments.
enum class ResultType { kScalar, kBoolean, kSameAsFirstArgument };

/// Maximum arity of any built-in.
inline constexpr int kMaxArity = 2;

struct Function {
  std::string_view name;
  int min_arity;
  int max_arity;
  ParamType params[kMaxArity];
  ResultType result;
  /// Preconditions: `count` within [min_arity, max_arity]; every argument is
  /// defined and of its parameter type. `texts` are the arguments as written.
  Value (*apply)(const Value* args, int count, const std::string_view* texts);
  const char* summary;
};

/// The built-in table, sorted by name.
const std::vector<Function>& functions();
/// nullptr when there is no function of that name.
const Function* find_function(std::string_view name);

/// "a series", "a scalar", "a scalar or a series".
const char* param_phrase(ParamType type);

}  // namespace proofline::rules
