// The static check: names, functions, arity and types, each with its position.

#include <gtest/gtest.h>

#include "tests/rules/rules_test_util.h"

namespace proofline::rules {
namespace {

using testing::error_of;

const MetricDeclarations kDeclared = {{"sigma_arm", MetricKind::kSeries},
                                      {"sigma_gamma", MetricKind::kSeries},
                                      {"k", MetricKind::kScalar}};

TEST(RuleCheck, UnknownNameListsMetricsAndLets) {
  EXPECT_EQ(error_of("ratio(sigma_gama) > 1", kDeclared, {{"gain", Type::kScalar}}),
            "rule.confirmed:7: unknown name 'sigma_gama'; did you mean 'sigma_gamma'? (metrics: k, "
            "sigma_arm, sigma_gamma; "
            "lets: gain)");
}

TEST(RuleCheck, UnknownNameSaysNoneWhenNothingIsDeclared) {
  EXPECT_EQ(error_of("x > 1"), "rule.confirmed:1: unknown name 'x' (metrics: none; lets: none)");
}

TEST(RuleCheck, UnknownFunctionIsNamedWithTheAvailableOnes) {
  const std::string error = error_of("medain(sigma_arm) > 1", kDeclared);
  EXPECT_EQ(error.rfind("rule.confirmed:1: unknown function 'medain' (functions: abs, argmax,", 0),
            0u)
      << error;
}

TEST(RuleCheck, FunctionNameWithoutCallIsExplained) {
  EXPECT_EQ(error_of("max > 1", kDeclared),
            "rule.confirmed:1: unknown name 'max' (a function: write max(...))");
}

TEST(RuleCheck, CallingAMetricIsRefused) {
  EXPECT_EQ(error_of("k(1) > 1", kDeclared),
            "rule.confirmed:1: expected a function before '(', found metric 'k'");
}

TEST(RuleCheck, TooManyArgumentsGiveTheArity) {
  EXPECT_EQ(error_of("1 < max(sigma_arm, sigma_gamma)", kDeclared),
            "rule.confirmed:5: max expects 1 argument, got 2");
}

TEST(RuleCheck, TooFewArgumentsGiveTheArity) {
  EXPECT_EQ(error_of("at(sigma_arm) > 0", kDeclared),
            "rule.confirmed:1: at expects 2 arguments, got 1");
  EXPECT_EQ(error_of("increasing()", kDeclared),
            "rule.confirmed:1: increasing expects 1 or 2 arguments, got 0");
}

TEST(RuleCheck, ScalarWhereASeriesIsNeededIsATypeError) {
  EXPECT_EQ(error_of("first(k) > 0", kDeclared),
            "rule.confirmed:7: first expects a series as argument 1, found a scalar");
}

TEST(RuleCheck, SeriesWhereAScalarIsNeededIsATypeError) {
  EXPECT_EQ(error_of("at(sigma_arm, sigma_gamma) > 0", kDeclared),
            "rule.confirmed:15: at expects a scalar as argument 2, found a series");
}

TEST(RuleCheck, ComparingASeriesIsATypeError) {
  EXPECT_EQ(error_of("sigma_arm > 1", kDeclared),
            "rule.confirmed:1: expected a scalar on the left of '>', found a series");
}

TEST(RuleCheck, ArithmeticOnABooleanIsATypeError) {
  EXPECT_EQ(error_of("(k > 1) + 1 > 0", kDeclared),
            "rule.confirmed:1: expected a scalar or a series on the left of '+', found a "
            "boolean");
}

TEST(RuleCheck, LogicOnAScalarIsATypeError) {
  EXPECT_EQ(error_of("k > 1 && k", kDeclared),
            "rule.confirmed:10: expected a boolean on the right of '&&', found a scalar");
  EXPECT_EQ(error_of("!k", kDeclared),
            "rule.confirmed:2: expected a boolean after '!', found a scalar");
}

TEST(RuleCheck, NegatingABooleanIsATypeError) {
  EXPECT_EQ(error_of("-(k > 1)", kDeclared),
            "rule.confirmed:2: expected a scalar or a series after '-', found a boolean");
}

TEST(RuleCheck, EqualityNeedsTheSameTypeOnBothSides) {
  EXPECT_EQ(error_of("(k > 1) == k", kDeclared),
            "rule.confirmed:12: expected a boolean (as on its left) on the right of '==', found "
            "a scalar");
}

TEST(RuleCheck, ResultTypesFollowTheOperands) {
  const auto type_of = [](const std::string& text) {
    Expression expression = parse(text, "test");
    Scope scope;
    scope.metrics = &kDeclared;
    return check(expression, scope);
  };
  EXPECT_EQ(type_of("sigma_arm / sigma_gamma"), Type::kSeries);
  EXPECT_EQ(type_of("2 * sigma_arm"), Type::kSeries);
  EXPECT_EQ(type_of("abs(sigma_arm)"), Type::kSeries);
  EXPECT_EQ(type_of("abs(k)"), Type::kScalar);
  EXPECT_EQ(type_of("ratio(sigma_arm) - 1"), Type::kScalar);
  EXPECT_EQ(type_of("increasing(sigma_arm)"), Type::kBoolean);
}

TEST(RuleCheck, LetOfUnknownTypePassesTheCheck) {
  // Condition::compile with let names only: the type is checked at run time.
  EXPECT_EQ(error_of("g > 1 && first(g) > 0", kDeclared, {{"g", Type::kAny}}), "");
}

}  // namespace
}  // namespace proofline::rules
