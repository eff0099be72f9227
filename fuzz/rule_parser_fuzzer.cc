// libFuzzer target for the rule language: any bytes are compiled as a condition,
// as a let and as a branch of a rule, and whatever compiles is evaluated on
// ordinary, empty, NaN-bearing and missing metrics. Beyond "no crash, no
// sanitizer report", it checks the contracts: a RuleError names its expression
// and a column inside the text, and a verdict's reason matches its decision.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

#include "src/rules/rule.h"

namespace {

using proofline::rules::Condition;
using proofline::rules::Decision;
using proofline::rules::MetricDeclarations;
using proofline::rules::MetricKind;
using proofline::rules::MetricSet;
using proofline::rules::Rule;
using proofline::rules::RuleError;
using proofline::rules::RuleText;
using proofline::rules::RuleVerdict;
using proofline::rules::Series;

void require(bool condition) {
  if (!condition) std::abort();
}

const MetricDeclarations& declarations() {
  static const MetricDeclarations declared = {
      {"y", MetricKind::kSeries}, {"s", MetricKind::kSeries}, {"k", MetricKind::kScalar}};
  return declared;
}

const std::vector<MetricSet>& metric_sets() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  static const std::vector<MetricSet> sets = {
      {{"y", Series{"alpha", {1, 2, 3, 4, 5}, {0.3, 0.8, 1.1, 0.9, 0.4}}},
       {"s", Series{"alpha", {1, 2, 3, 4, 5}, {2, 2, 0, -1, 3}}},
       {"k", 2.0}},
      {{"y", Series{"alpha", {}, {}}}, {"s", Series{"beta", {1}, {0}}}, {"k", 0.0}},
      {{"y", Series{"alpha", {1, 2}, {nan, 1}}}, {"k", nan}},
      {{"y", 1.0}, {"s", Series{"alpha", {2, 1}, {1, 1}}}},
      {},
  };
  return sets;
}

void check_error(const RuleError& error, const std::string& where, const std::string& text) {
  require(error.where() == where);
  require(error.column() >= 1 && error.column() <= static_cast<int>(text.size()) + 1);
  require(!error.detail().empty());
}

void check_verdict(const RuleVerdict& verdict) {
  switch (verdict.decision) {
    case Decision::kConfirmed:
      require(verdict.reason == "confirmed holds");
      break;
    case Decision::kBroken:
      require(verdict.reason == "broken holds");
      break;
    case Decision::kInconclusive:
      require(verdict.reason == "neither branch holds" || verdict.reason == "both branches hold" ||
              verdict.reason.rfind("undefined: ", 0) == 0);
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);

  // As a condition over the metrics and one let.
  try {
    const Rule rule =
        Rule::compile({{{"gain", "ratio(y)"}}, "gain > 1", "gain <= 1"}, declarations());
    const Condition condition =
        Condition::compile(text, "fuzz.condition", declarations(), rule.let_names());
    for (const MetricSet& metrics : metric_sets()) {
      const auto truth = rule.evaluate(condition, metrics);
      require(truth.value.has_value() || !truth.reason.empty());
    }
  } catch (const RuleError& error) {
    check_error(error, "fuzz.condition", text);
  }

  // As a let of any type, used by branches that do not depend on its type.
  try {
    const Rule rule = Rule::compile({{{"x", text}}, "k > 1", "k <= 1"}, declarations());
    for (const MetricSet& metrics : metric_sets()) check_verdict(rule.evaluate(metrics));
  } catch (const RuleError& error) {
    check_error(error, "rule.let.x", text);
  }

  // As the confirmed branch.
  try {
    const Rule rule = Rule::compile({{}, text, "k <= 1"}, declarations());
    for (const MetricSet& metrics : metric_sets()) check_verdict(rule.evaluate(metrics));
  } catch (const RuleError& error) {
    check_error(error, "rule.confirmed", text);
  }
  return 0;
}
