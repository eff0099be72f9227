// Every built-in against a direct computation on the same data.

#include "src/rules/functions.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tests/rules/rules_test_util.h"

namespace proofline::rules {
namespace {

using testing::evaluate_text;
using testing::series;

// A hump: rises then falls, with a unique interior maximum and minimum at the end.
const std::vector<double> kX = {1.0, 1.25, 1.5, 2.0, 3.0};
const std::vector<double> kY = {0.30, 0.80, 1.10, 0.90, 0.25};

MetricSet hump() { return {{"s", series(kX, kY)}, {"k", 2.5}}; }

double scalar(const std::string& text, const MetricSet& metrics = hump()) {
  const Value value = evaluate_text(text, metrics);
  EXPECT_TRUE(value.defined) << text << ": " << value.reason;
  EXPECT_EQ(value.type, Type::kScalar) << text;
  return value.scalar;
}

bool boolean(const std::string& text, const MetricSet& metrics = hump()) {
  const Value value = evaluate_text(text, metrics);
  EXPECT_TRUE(value.defined) << text << ": " << value.reason;
  EXPECT_EQ(value.type, Type::kBoolean) << text;
  return value.boolean;
}

std::string reason(const std::string& text, const MetricSet& metrics) {
  const Value value = evaluate_text(text, metrics);
  EXPECT_FALSE(value.defined) << text;
  return value.reason;
}

TEST(RuleFunctions, TableIsSortedByNameForLookup) {
  const auto& table = functions();
  for (size_t i = 1; i < table.size(); ++i) {
    EXPECT_LT(std::string(table[i - 1].name), std::string(table[i].name));
  }
  for (const Function& f : table) EXPECT_EQ(find_function(f.name), &f);
  EXPECT_EQ(find_function("medain"), nullptr);
}

TEST(RuleFunctions, FirstAndLastAreTheEndValues) {
  EXPECT_EQ(scalar("first(s)"), kY.front());
  EXPECT_EQ(scalar("last(s)"), kY.back());
}

TEST(RuleFunctions, FirstXAndLastXAreTheEndAbscissae) {
  EXPECT_EQ(scalar("first_x(s)"), kX.front());
  EXPECT_EQ(scalar("last_x(s)"), kX.back());
}

TEST(RuleFunctions, MinAndMaxAreTheExtremeValues) {
  EXPECT_EQ(scalar("min(s)"), *std::min_element(kY.begin(), kY.end()));
  EXPECT_EQ(scalar("max(s)"), *std::max_element(kY.begin(), kY.end()));
}

TEST(RuleFunctions, MeanIsTheArithmeticMean) {
  EXPECT_DOUBLE_EQ(scalar("mean(s)"), std::accumulate(kY.begin(), kY.end(), 0.0) / kY.size());
}

TEST(RuleFunctions, ArgmaxAndArgminReturnTheXOfTheExtreme) {
  EXPECT_EQ(scalar("argmax(s)"), kX[2]);
  EXPECT_EQ(scalar("argmin(s)"), kX[4]);
}

TEST(RuleFunctions, ArgmaxTakesTheFirstXOnTies) {
  const MetricSet metrics = {{"s", series({1, 2, 3, 4}, {0, 5, 5, 1})}};
  EXPECT_EQ(scalar("argmax(s)", metrics), 2.0);
  EXPECT_EQ(scalar("argmin(s)", metrics), 1.0);
}

TEST(RuleFunctions, AtReturnsTheValueOnAGridPoint) {
  for (size_t i = 0; i < kX.size(); ++i) {
    EXPECT_EQ(scalar("at(s, " + format_number(kX[i]) + ")"), kY[i]) << kX[i];
  }
}

TEST(RuleFunctions, AtInterpolatesLinearlyBetweenGridPoints) {
  // x = 1.75 lies halfway between 1.5 and 2.0; x = 2.25 a quarter of the way to 3.
  EXPECT_DOUBLE_EQ(scalar("at(s, 1.75)"), 0.5 * (kY[2] + kY[3]));
  EXPECT_DOUBLE_EQ(scalar("at(s, 2.25)"), kY[3] + 0.25 * (kY[4] - kY[3]));
}

TEST(RuleFunctions, AtRefusesToExtrapolate) {
  EXPECT_EQ(reason("at(s, 3.5)", hump()),
            "at(s, 3.5): alpha = 3.5 is outside the range [1, 3] of s (at does not extrapolate)");
  EXPECT_FALSE(evaluate_text("at(s, 0.99)", hump()).defined);
}

TEST(RuleFunctions, AtNamesAnUnnamedAbscissaX) {
  EXPECT_EQ(reason("at(s, 0)", {{"s", series({1, 2}, {1, 2}, "")}}),
            "at(s, 0): x = 0 is outside the range [1, 2] of s (at does not extrapolate)");
}

TEST(RuleFunctions, AbsOfAScalarIsItsMagnitude) {
  EXPECT_EQ(scalar("abs(-2.5)"), 2.5);
  EXPECT_EQ(scalar("abs(k - 3)"), std::fabs(2.5 - 3.0));
}

TEST(RuleFunctions, AbsOfASeriesActsOnEveryValue) {
  const std::vector<double> y = {-1.0, 2.0, -3.0};
  const MetricSet metrics = {{"s", series({1, 2, 3}, y)}};
  const Value value = evaluate_text("abs(s)", metrics);
  ASSERT_TRUE(value.defined);
  ASSERT_EQ(value.type, Type::kSeries);
  for (size_t i = 0; i < y.size(); ++i) EXPECT_EQ(value.series->y[i], std::fabs(y[i]));
  EXPECT_EQ(value.series->x, (std::vector<double>{1, 2, 3}));
}

TEST(RuleFunctions, CountIsTheNumberOfPointsAndZeroWhenEmpty) {
  EXPECT_EQ(scalar("count(s)"), static_cast<double>(kY.size()));
  EXPECT_EQ(scalar("count(e)", {{"e", series({}, {})}}), 0.0);
}

TEST(RuleFunctions, IncreasingWithoutToleranceIsStrict) {
  EXPECT_TRUE(boolean("increasing(s)", {{"s", series({1, 2, 3}, {1, 2, 3})}}));
  EXPECT_FALSE(boolean("increasing(s)", {{"s", series({1, 2, 3}, {1, 2, 2})}}));
  EXPECT_FALSE(boolean("increasing(s)", hump()));
}

TEST(RuleFunctions, IncreasingToleranceForgivesSmallerDips) {
  const MetricSet metrics = {{"s", series({1, 2, 3, 4}, {1.0, 2.0, 1.95, 3.0})}};
  // The dip is 0.05: forgiven by a larger tolerance, not by a smaller one.
  EXPECT_TRUE(boolean("increasing(s, 0.06)", metrics));
  EXPECT_FALSE(boolean("increasing(s, 0.04)", metrics));
}

TEST(RuleFunctions, DecreasingMirrorsIncreasing) {
  EXPECT_TRUE(boolean("decreasing(s)", {{"s", series({1, 2, 3}, {3, 2, 1})}}));
  EXPECT_FALSE(boolean("decreasing(s)", {{"s", series({1, 2, 3}, {3, 3, 1})}}));
  const MetricSet bump = {{"s", series({1, 2, 3}, {3.0, 3.05, 1.0})}};
  EXPECT_TRUE(boolean("decreasing(s, 0.06)", bump));
  EXPECT_FALSE(boolean("decreasing(s, 0.04)", bump));
}

TEST(RuleFunctions, NegativeToleranceIsUndefined) {
  EXPECT_EQ(reason("increasing(s, -1)", hump()), "increasing(s, -1): tolerance -1 is negative");
}

TEST(RuleFunctions, MonotonicityNeedsTwoPoints) {
  EXPECT_EQ(reason("increasing(s)", {{"s", series({1}, {1})}}),
            "increasing(s): series s has 1 point, needs at least 2");
}

TEST(RuleFunctions, RatioIsLastOverFirst) {
  EXPECT_DOUBLE_EQ(scalar("ratio(s)"), kY.back() / kY.front());
}

TEST(RuleFunctions, RatioWithZeroFirstValueIsUndefined) {
  EXPECT_EQ(reason("ratio(s)", {{"s", series({1, 2}, {0, 1})}}), "ratio(s): first value of s is 0");
}

TEST(RuleFunctions, SpreadIsRangeOverAbsoluteMean) {
  const double mean = std::accumulate(kY.begin(), kY.end(), 0.0) / kY.size();
  const double range =
      *std::max_element(kY.begin(), kY.end()) - *std::min_element(kY.begin(), kY.end());
  EXPECT_DOUBLE_EQ(scalar("spread(s)"), range / std::fabs(mean));
  // A negative mean still gives a non-negative spread.
  EXPECT_DOUBLE_EQ(scalar("spread(-s)"), range / std::fabs(mean));
}

TEST(RuleFunctions, SpreadWithZeroMeanIsUndefined) {
  EXPECT_EQ(reason("spread(s)", {{"s", series({1, 2}, {-1, 1})}}), "spread(s): mean of s is 0");
}

TEST(RuleFunctions, MaxStepAndMinStepAreTheExtremeDifferences) {
  std::vector<double> steps;
  for (size_t i = 1; i < kY.size(); ++i) steps.push_back(kY[i] - kY[i - 1]);
  EXPECT_DOUBLE_EQ(scalar("max_step(s)"), *std::max_element(steps.begin(), steps.end()));
  EXPECT_DOUBLE_EQ(scalar("min_step(s)"), *std::min_element(steps.begin(), steps.end()));
}

TEST(RuleFunctions, InteriorMaxDetectsAHump) {
  EXPECT_TRUE(boolean("interior_max(s)"));
  EXPECT_FALSE(boolean("interior_max(s)", {{"s", series({1, 2, 3}, {1, 2, 3})}}));
}

TEST(RuleFunctions, InteriorMaxIgnoresAPlateauThatReachesAnEnd) {
  EXPECT_FALSE(boolean("interior_max(s)", {{"s", series({1, 2, 3}, {1, 3, 3})}}));
}

TEST(RuleFunctions, InteriorMinDetectsAValley) {
  EXPECT_TRUE(boolean("interior_min(s)", {{"s", series({1, 2, 3}, {2, 1, 3})}}));
  EXPECT_FALSE(boolean("interior_min(s)"));
}

TEST(RuleFunctions, InteriorExtremesNeedThreePoints) {
  EXPECT_EQ(reason("interior_max(s)", {{"s", series({1, 2}, {1, 2})}}),
            "interior_max(s): series s has 2 points, needs at least 3");
}

TEST(RuleFunctions, EveryValueFunctionOfAnEmptySeriesIsUndefined) {
  const MetricSet empty = {{"y", series({}, {})}};
  for (const char* name : {"first", "last", "first_x", "last_x", "min", "max", "mean", "argmax",
                           "argmin", "ratio", "spread", "max_step", "min_step"}) {
    EXPECT_EQ(reason(std::string(name) + "(y)", empty),
              std::string(name) + "(y): series y is empty");
  }
}

TEST(RuleFunctions, EveryBuiltinIsListedWithItsArity) {
  const auto& infos = builtin_functions();
  ASSERT_EQ(infos.size(), functions().size());
  for (size_t i = 0; i < infos.size(); ++i) {
    EXPECT_EQ(infos[i].name, functions()[i].name);
    EXPECT_LE(infos[i].min_arity, infos[i].max_arity);
    EXPECT_FALSE(infos[i].summary.empty());
  }
}

}  // namespace
}  // namespace proofline::rules
