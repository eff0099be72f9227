#include "src/rules/rule.h"

#include <set>

#include "src/rules/evaluator.h"
#include "src/rules/explain.h"
#include "src/rules/expression.h"
#include "src/rules/functions.h"
#include "src/rules/parser.h"
#include "src/rules/type_check.h"

namespace proofline::rules {
namespace {

std::shared_ptr<const Expression> compile_expression(const std::string& text,
                                                     const std::string& where, const Scope& scope,
                                                     bool boolean, Type* type) {
  auto expression = std::make_shared<Expression>(parse(text, where));
  *type = check(*expression, scope);
  if (boolean) require_boolean(*expression, *type);
  return expression;
}

Truth to_truth(const Expression& expression, const Value& value) {
  Truth truth;
  if (!value.defined) {
    truth.reason = value.reason;
  } else if (value.type != Type::kBoolean) {
    truth.reason = expression.text() + ": expected a boolean, found " + type_phrase(value.type);
  } else {
    truth.value = value.boolean;
  }
  return truth;
}

void check_let_name(const std::string& name, const std::string& where,
                    const MetricDeclarations& metrics, const std::set<std::string>& seen) {
  const auto is_letter = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  bool identifier = !name.empty() && is_letter(name[0]);
  for (char c : name) identifier = identifier && (is_letter(c) || (c >= '0' && c <= '9'));
  if (!identifier) {
    throw RuleError(where, 1, "expected a let name (letters, digits, '_'), found '" + name + "'");
  }
  if (find_function(name) != nullptr) {
    throw RuleError(where, 1, "expected a let name that is not a function, found '" + name + "'");
  }
  if (metrics.count(name) != 0) {
    throw RuleError(where, 1, "expected a let name that is not a metric, found '" + name + "'");
  }
  if (seen.count(name) != 0) {
    throw RuleError(where, 1, "expected each let defined once, found '" + name + "' again");
  }
}

}  // namespace

const char* to_string(Decision decision) {
  switch (decision) {
    case Decision::kConfirmed:
      return "CONFIRMED";
    case Decision::kBroken:
      return "BROKEN";
    case Decision::kInconclusive:
      return "INCONCLUSIVE";
  }
  return "?";
}

Condition Condition::compile(const std::string& text, const std::string& where,
                             const MetricDeclarations& metrics,
                             const std::vector<std::string>& let_names) {
  Scope scope;
  scope.metrics = &metrics;
  for (const std::string& name : let_names) scope.lets.emplace_back(name, Type::kAny);
  Condition condition;
  condition.text_ = text;
  Type type;
  condition.expression_ = compile_expression(text, where, scope, true, &type);
  return condition;
}

Rule Rule::compile(const RuleText& text, const MetricDeclarations& metrics) {
  Rule rule;
  rule.text_ = text;
  rule.metrics_ = metrics;
  Scope scope;
  scope.metrics = &rule.metrics_;
  std::set<std::string> seen;
  for (const auto& [name, definition] : text.let) {
    const std::string where = "rule.let." + name;
    check_let_name(name, where, metrics, seen);
    Type type;
    rule.lets_.emplace_back(name, compile_expression(definition, where, scope, false, &type));
    scope.lets.emplace_back(name, type);
    seen.insert(name);
  }
  Type type;
  rule.confirmed_ = compile_expression(text.confirmed, "rule.confirmed", scope, true, &type);
  rule.broken_ = compile_expression(text.broken, "rule.broken", scope, true, &type);
  return rule;
}

Condition Rule::compile_condition(const std::string& text, const std::string& where) const {
  Scope scope;
  scope.metrics = &metrics_;
  for (const auto& [name, expression] : lets_) {
    scope.lets.emplace_back(name, expression->root().type);
  }
  Condition condition;
  condition.text_ = text;
  Type type;
  condition.expression_ = compile_expression(text, where, scope, true, &type);
  return condition;
}

std::vector<std::string> Rule::let_names() const {
  std::vector<std::string> names;
  for (const auto& [name, expression] : lets_) names.push_back(name);
  return names;
}

namespace {

LetValues compute_lets(
    const std::vector<std::pair<std::string, std::shared_ptr<const Expression>>>& lets,
    const MetricSet& metrics, std::map<std::string, double>* scalars) {
  LetValues values;
  values.reserve(lets.size());
  Environment environment{&metrics, &values};
  for (const auto& [name, expression] : lets) {
    Value value = evaluate(*expression, environment);
    if (scalars != nullptr && value.defined && value.type == Type::kScalar) {
      (*scalars)[name] = value.scalar;
    }
    values.emplace_back(name, std::move(value));
  }
  return values;
}

}  // namespace

RuleVerdict Rule::evaluate(const MetricSet& metrics) const {
  RuleVerdict verdict;
  const LetValues lets = compute_lets(lets_, metrics, &verdict.lets);
  const Environment environment{&metrics, &lets};
  const Truth confirmed = to_truth(*confirmed_, rules::evaluate(*confirmed_, environment));
  const Truth broken = to_truth(*broken_, rules::evaluate(*broken_, environment));
  verdict.decision = Decision::kInconclusive;
  if (!confirmed.value) {
    verdict.reason = "undefined: " + confirmed.reason;
  } else if (!broken.value) {
    verdict.reason = "undefined: " + broken.reason;
  } else if (*confirmed.value && *broken.value) {
    verdict.reason = "both branches hold";
  } else if (*confirmed.value) {
    verdict.decision = Decision::kConfirmed;
    verdict.reason = "confirmed holds";
  } else if (*broken.value) {
    verdict.decision = Decision::kBroken;
    verdict.reason = "broken holds";
  } else {
    verdict.reason = "neither branch holds";
  }
  return verdict;
}

std::vector<Comparison> Rule::comparisons(const MetricSet& metrics) const {
  const LetValues lets = compute_lets(lets_, metrics, nullptr);
  const Environment environment{&metrics, &lets};
  std::vector<Comparison> out;
  collect_comparisons(*confirmed_, "confirmed", environment, &out);
  collect_comparisons(*broken_, "broken", environment, &out);
  return out;
}

std::vector<std::string> Rule::metrics_used() const {
  std::set<std::string> lets_read, metrics;
  collect_let_names(*confirmed_, &lets_read);
  collect_let_names(*broken_, &lets_read);
  collect_metric_names(*confirmed_, &metrics);
  collect_metric_names(*broken_, &metrics);
  // A let may read earlier lets: walk them from the last definition back.
  for (auto it = lets_.rbegin(); it != lets_.rend(); ++it) {
    if (lets_read.count(it->first) == 0) continue;
    collect_let_names(*it->second, &lets_read);
    collect_metric_names(*it->second, &metrics);
  }
  return {metrics.begin(), metrics.end()};
}

Truth Rule::evaluate(const Condition& condition, const MetricSet& metrics) const {
  const LetValues lets = compute_lets(lets_, metrics, nullptr);
  const Environment environment{&metrics, &lets};
  return to_truth(*condition.expression_, rules::evaluate(*condition.expression_, environment));
}

const std::vector<FunctionInfo>& builtin_functions() {
  static const std::vector<FunctionInfo> infos = [] {
    std::vector<FunctionInfo> result;
    for (const Function& f : functions()) {
      result.push_back({std::string(f.name), f.min_arity, f.max_arity, f.summary});
    }
    return result;
  }();
  return infos;
}

}  // namespace proofline::rules
