// Series arithmetic, three-valued logic and the reasons of undefined results.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/rules/rules_test_util.h"

namespace proofline::rules {
namespace {

using testing::evaluate_text;
using testing::series;

const double kNaN = std::numeric_limits<double>::quiet_NaN();

Series series_of(const std::string& text, const MetricSet& metrics) {
  const Value value = evaluate_text(text, metrics);
  EXPECT_TRUE(value.defined) << text << ": " << value.reason;
  EXPECT_EQ(value.type, Type::kSeries) << text;
  return value.defined ? *value.series : Series{};
}

std::string reason(const std::string& text, const MetricSet& metrics) {
  const Value value = evaluate_text(text, metrics);
  EXPECT_FALSE(value.defined) << text;
  return value.reason;
}

// Three-valued truth as a string: "true", "false" or "undefined".
std::string truth(const std::string& text, const MetricSet& metrics) {
  const Value value = evaluate_text(text, metrics);
  if (!value.defined) return "undefined";
  EXPECT_EQ(value.type, Type::kBoolean);
  return value.boolean ? "true" : "false";
}

const MetricSet kPair = {
    {"arm", series({1, 2, 3}, {0.02, 0.03, 0.05})},
    {"gamma", series({1, 2, 3}, {0.015, 0.02, 0.04})},
    {"k", 2.0},
};

TEST(RuleSeries, SeriesDividedBySeriesIsElementWise) {
  const Series ratio = series_of("gamma / arm", kPair);
  const Series& a = std::get<Series>(kPair.at("arm"));
  const Series& g = std::get<Series>(kPair.at("gamma"));
  ASSERT_EQ(ratio.y.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(ratio.y[i], g.y[i] / a.y[i]);
  EXPECT_EQ(ratio.x, a.x);
  EXPECT_EQ(ratio.x_name, "alpha");
}

TEST(RuleSeries, ScalarOnEitherSideBroadcasts) {
  const Series& a = std::get<Series>(kPair.at("arm"));
  const Series left = series_of("k * arm", kPair);
  const Series right = series_of("arm - k", kPair);
  const Series over = series_of("1 / arm", kPair);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(left.y[i], 2.0 * a.y[i]);
    EXPECT_DOUBLE_EQ(right.y[i], a.y[i] - 2.0);
    EXPECT_DOUBLE_EQ(over.y[i], 1.0 / a.y[i]);
  }
}

TEST(RuleSeries, NegatedSeriesNegatesEveryValue) {
  const Series negated = series_of("-arm", kPair);
  const Series& a = std::get<Series>(kPair.at("arm"));
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(negated.y[i], -a.y[i]);
}

TEST(RuleSeries, FunctionsApplyToComputedSeries) {
  const Value value = evaluate_text("max(gamma / arm)", kPair);
  ASSERT_TRUE(value.defined) << value.reason;
  EXPECT_DOUBLE_EQ(value.scalar, std::max({0.015 / 0.02, 0.02 / 0.03, 0.04 / 0.05}));
}

TEST(RuleSeries, DifferentXValuesMakeArithmeticUndefined) {
  const MetricSet metrics = {{"a", series({1, 2, 3}, {1, 1, 1})},
                             {"b", series({1, 2.5, 3}, {1, 1, 1})}};
  EXPECT_EQ(reason("a / b", metrics),
            "a / b: the x values of a and b differ at index 1 (2 and 2.5)");
}

TEST(RuleSeries, DifferentLengthsMakeArithmeticUndefined) {
  const MetricSet metrics = {{"a", series({1, 2, 3}, {1, 1, 1})}, {"b", series({1, 2}, {1, 1})}};
  EXPECT_EQ(reason("a + b", metrics), "a + b: the x values of a and b differ (3 and 2 points)");
}

TEST(RuleSeries, DifferentXNamesMakeArithmeticUndefined) {
  const MetricSet metrics = {{"a", series({1, 2}, {1, 1}, "alpha")},
                             {"b", series({1, 2}, {1, 1}, "beta")}};
  EXPECT_EQ(reason("a * b", metrics), "a * b: the x names of a and b differ ('alpha' and 'beta')");
}

TEST(RuleSeries, ElementWiseDivisionByZeroNamesTheX) {
  const MetricSet metrics = {{"a", series({1, 2}, {1, 1})}, {"b", series({1, 2}, {1, 0})}};
  EXPECT_EQ(reason("a / b", metrics), "a / b: division by zero at alpha = 2");
}

TEST(RuleSeries, SeriesWithNonIncreasingXIsUndefined) {
  const MetricSet metrics = {{"s", series({1, 3, 2}, {1, 1, 1})}};
  EXPECT_EQ(reason("count(s)", metrics),
            "metric s has an x that is not strictly increasing (x[2] = 2 after 3)");
}

TEST(RuleSeries, SeriesWithMismatchedLengthsIsUndefined) {
  const MetricSet metrics = {{"s", series({1, 2, 3}, {1, 1})}};
  EXPECT_EQ(reason("first(s)", metrics), "metric s has 3 x values and 2 y values");
}

TEST(RuleUndefined, MissingMetricIsNamed) {
  const MetricDeclarations declared = {{"sigma_gamma", MetricKind::kSeries}};
  Expression expression = parse("first(sigma_gamma) > 0", "test");
  Scope scope;
  scope.metrics = &declared;
  check(expression, scope);
  const MetricSet none;
  const Value value = evaluate(expression, Environment{&none, nullptr});
  EXPECT_FALSE(value.defined);
  EXPECT_EQ(value.reason, "metric sigma_gamma is missing");
}

TEST(RuleUndefined, NaNMetricIsNamed) {
  EXPECT_EQ(reason("k > 1", {{"k", kNaN}}), "metric k is NaN");
  EXPECT_EQ(reason("k > 1", {{"k", std::numeric_limits<double>::infinity()}}),
            "metric k is not finite");
}

TEST(RuleUndefined, NaNInsideASeriesIsNamedWithItsIndex) {
  EXPECT_EQ(reason("max(s) < 1", {{"s", series({1, 2, 3}, {1, kNaN, 1})}}),
            "metric s has y[1] NaN");
  EXPECT_EQ(reason("max(s) < 1", {{"s", series({1, kNaN}, {1, 1})}}), "metric s has x[1] NaN");
}

TEST(RuleUndefined, MetricOfTheWrongKindAtRunTimeIsUndefined) {
  const MetricDeclarations declared = {{"y", MetricKind::kSeries}};
  Expression expression = parse("last(y) > 0", "test");
  Scope scope;
  scope.metrics = &declared;
  check(expression, scope);
  const MetricSet metrics = {{"y", 3.0}};
  EXPECT_EQ(evaluate(expression, Environment{&metrics, nullptr}).reason,
            "metric y is a scalar, declared a series");
}

TEST(RuleUndefined, ScalarDivisionByZeroQuotesTheSubExpression) {
  EXPECT_EQ(reason("(k + 1) / (k - 2) > 0", {{"k", 2.0}}), "(k + 1) / (k - 2): division by zero");
}

TEST(RuleUndefined, OverflowIsUndefined) {
  EXPECT_EQ(reason("k * k > 0", {{"k", 1e300}}), "k * k: result is not finite");
}

TEST(RuleUndefined, EmptySeriesReasonQuotesTheCall) {
  EXPECT_EQ(reason("first(y) > 0", {{"y", series({}, {})}}), "first(y): series y is empty");
}

TEST(RuleUndefined, UndefinedPropagatesThroughArithmeticAndComparison) {
  const MetricSet metrics = {{"y", series({}, {})}, {"k", 1.0}};
  EXPECT_EQ(reason("-(k + first(y)) * 2 <= abs(k)", metrics), "first(y): series y is empty");
  EXPECT_EQ(reason("!(first(y) > k)", metrics), "first(y): series y is empty");
}

// The truth table of && and || with U = undefined (an empty series' first value).
class ThreeValuedLogic : public ::testing::Test {
 protected:
  const MetricSet metrics_ = {{"e", series({}, {})}};
  static constexpr const char* kTrue = "1 < 2";
  static constexpr const char* kFalse = "1 > 2";
  static constexpr const char* kUndefined = "first(e) > 0";
  std::string of(const std::string& a, const char* op, const std::string& b) {
    return truth("(" + a + ") " + op + " (" + b + ")", metrics_);
  }
};

TEST_F(ThreeValuedLogic, FalseAndUndefinedIsFalseEitherWay) {
  EXPECT_EQ(of(kFalse, "&&", kUndefined), "false");
  EXPECT_EQ(of(kUndefined, "&&", kFalse), "false");
}

TEST_F(ThreeValuedLogic, TrueAndUndefinedIsUndefined) {
  EXPECT_EQ(of(kTrue, "&&", kUndefined), "undefined");
  EXPECT_EQ(of(kUndefined, "&&", kTrue), "undefined");
  EXPECT_EQ(of(kUndefined, "&&", kUndefined), "undefined");
}

TEST_F(ThreeValuedLogic, TrueOrUndefinedIsTrueEitherWay) {
  EXPECT_EQ(of(kTrue, "||", kUndefined), "true");
  EXPECT_EQ(of(kUndefined, "||", kTrue), "true");
}

TEST_F(ThreeValuedLogic, FalseOrUndefinedIsUndefined) {
  EXPECT_EQ(of(kFalse, "||", kUndefined), "undefined");
  EXPECT_EQ(of(kUndefined, "||", kFalse), "undefined");
  EXPECT_EQ(of(kUndefined, "||", kUndefined), "undefined");
}

TEST_F(ThreeValuedLogic, NotOfUndefinedIsUndefined) {
  EXPECT_EQ(truth(std::string("!(") + kUndefined + ")", metrics_), "undefined");
}

TEST_F(ThreeValuedLogic, DefinedOperandsFollowBooleanLogic) {
  for (const char* a : {kTrue, kFalse}) {
    for (const char* b : {kTrue, kFalse}) {
      const bool x = std::string(a) == kTrue;
      const bool y = std::string(b) == kTrue;
      EXPECT_EQ(of(a, "&&", b), (x && y) ? "true" : "false");
      EXPECT_EQ(of(a, "||", b), (x || y) ? "true" : "false");
    }
  }
}

TEST_F(ThreeValuedLogic, UndefinedResultKeepsTheFirstReason) {
  const MetricSet metrics = {{"e", series({}, {})}, {"f", series({}, {})}};
  const Value value = evaluate_text("first(e) > 0 && first(f) > 0", metrics);
  EXPECT_EQ(value.reason, "first(e): series e is empty");
}

TEST(RuleComparison, BooleansCompareForEquality) {
  EXPECT_EQ(truth("(1 < 2) == (3 < 4)", {}), "true");
  EXPECT_EQ(truth("(1 < 2) != (3 > 4)", {}), "true");
}

}  // namespace
}  // namespace proofline::rules
