// Rule::comparisons and Rule::metrics_used: what a report shows of a verdict. Each
// side is checked against the value computed here by hand from the metrics.
#include <gtest/gtest.h>

#include <cmath>

#include "src/rules/rule.h"
#include "tests/rules/rules_test_util.h"

namespace proofline::rules {
namespace {

using testing::series;

Rule arm_rule() {
  RuleText text;
  text.let = {{"arm_gain", "last(sigma_arm) / first(sigma_arm)"}, {"flat", "abs(slope) < 0.1"}};
  text.confirmed = "arm_gain >= 1.2 && flat";
  text.broken = "arm_gain < 1.2";
  return Rule::compile(text, {{"sigma_arm", MetricKind::kSeries},
                              {"slope", MetricKind::kScalar},
                              {"unused", MetricKind::kScalar}});
}

TEST(RuleComparisons, EverySideIsEvaluatedWithTheMarginOfEachComparison) {
  const MetricSet metrics = {{"sigma_arm", series({1, 2}, {0.03, 0.0609})}, {"slope", -0.04}};
  const std::vector<Comparison> found = arm_rule().comparisons(metrics);
  ASSERT_EQ(found.size(), 2u);  // confirmed: arm_gain >= 1.2; broken: arm_gain < 1.2
  const double gain = 0.0609 / 0.03;
  EXPECT_EQ(found[0].branch, "confirmed");
  EXPECT_EQ(found[0].left, "arm_gain");
  EXPECT_EQ(found[0].op, ">=");
  EXPECT_EQ(found[0].right, "1.2");
  EXPECT_DOUBLE_EQ(*found[0].left_value, gain);
  EXPECT_DOUBLE_EQ(*found[0].right_value, 1.2);
  EXPECT_DOUBLE_EQ(*found[0].margin, gain - 1.2);
  EXPECT_TRUE(*found[0].holds);
  EXPECT_EQ(found[1].branch, "broken");
  EXPECT_DOUBLE_EQ(*found[1].margin, 1.2 - gain);  // a < b holds by b − a
  EXPECT_FALSE(*found[1].holds);
}

TEST(RuleComparisons, ARuleWithoutLetsShowsItsFunctionCalls) {
  RuleText text;
  text.confirmed = "last(y) / first(y) >= 2";
  text.broken = "max(y) < 2";
  const Rule rule = Rule::compile(text, {{"y", MetricKind::kSeries}});
  const std::vector<Comparison> found = rule.comparisons({{"y", series({1, 2, 3}, {1, 3, 2.5})}});
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].left, "last(y) / first(y)");
  EXPECT_DOUBLE_EQ(*found[0].left_value, 2.5);
  EXPECT_EQ(found[1].left, "max(y)");
  EXPECT_DOUBLE_EQ(*found[1].left_value, 3.0);
  EXPECT_DOUBLE_EQ(*found[1].margin, -1.0);
}

TEST(RuleComparisons, AnUndefinedSideHasNoValueNoMarginAndAReason) {
  const std::vector<Comparison> found = arm_rule().comparisons({{"slope", 0.0}});
  ASSERT_FALSE(found.empty());
  EXPECT_FALSE(found[0].left_value);
  EXPECT_FALSE(found[0].margin);
  EXPECT_FALSE(found[0].holds);
  EXPECT_NE(found[0].reason.find("sigma_arm"), std::string::npos) << found[0].reason;
}

TEST(RuleMetricsUsed, CountsMetricsReadThroughLetsAndNotDeclaredOnesTheRuleIgnores) {
  EXPECT_EQ(arm_rule().metrics_used(), (std::vector<std::string>{"sigma_arm", "slope"}));
}

}  // namespace
}  // namespace proofline::rules
