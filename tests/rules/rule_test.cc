// Rule and Condition: compile-time refusal and the CONFIRMED / BROKEN /
// INCONCLUSIVE decision with its reason, on the docs/design.md §4 toy rule and the
// journal's "σ_arm rises AND σ_Γ flat ⇒ CONFIRMED; both rise ⇒ BROKEN".

#include "src/rules/rule.h"

#include <gtest/gtest.h>

#include <limits>

namespace proofline::rules {
namespace {

Series series(std::vector<double> x, std::vector<double> y) {
  return Series{"alpha", std::move(x), std::move(y)};
}

std::string compile_error(const RuleText& text, const MetricDeclarations& metrics) {
  try {
    Rule::compile(text, metrics);
  } catch (const RuleError& error) {
    return error.what();
  }
  return "";
}

// docs/design.md §4, exactly as written.
RuleText toy_text() { return {{{"gain", "last(y) / first(y)"}}, "gain >= 2", "gain < 2"}; }
const MetricDeclarations kToyMetrics = {{"y", MetricKind::kSeries}};

// The journal's pre-registered rule with fixed thresholds.
RuleText journal_text() {
  return {{{"arm_gain", "ratio(sigma_arm)"}, {"gamma_gain", "ratio(sigma_gamma)"}},
          "arm_gain >= 1.2 && abs(gamma_gain - 1) <= 0.1",
          "arm_gain >= 1.2 && gamma_gain >= 1.2"};
}
const MetricDeclarations kJournalMetrics = {{"sigma_arm", MetricKind::kSeries},
                                            {"sigma_gamma", MetricKind::kSeries}};
const std::vector<double> kAlpha = {1.0, 1.25, 1.5, 1.75, 2.0};

TEST(Rule, ToyRuleConfirmsWhenYAtLeastDoubles) {
  const Rule rule = Rule::compile(toy_text(), kToyMetrics);
  const RuleVerdict verdict = rule.evaluate({{"y", series({1, 2}, {1.0, 2.5})}});
  EXPECT_EQ(verdict.decision, Decision::kConfirmed);
  EXPECT_EQ(verdict.reason, "confirmed holds");
  EXPECT_DOUBLE_EQ(verdict.lets.at("gain"), 2.5 / 1.0);
}

TEST(Rule, ToyRuleBreaksWhenYGrowsLess) {
  const Rule rule = Rule::compile(toy_text(), kToyMetrics);
  const RuleVerdict verdict = rule.evaluate({{"y", series({1, 2}, {1.0, 1.5})}});
  EXPECT_EQ(verdict.decision, Decision::kBroken);
  EXPECT_EQ(verdict.reason, "broken holds");
}

TEST(Rule, JournalDataIsBrokenBecauseBothRise) {
  // The journal's clean leg: σ_arm ×2.10, σ_Γ ×1.98 in lockstep.
  const Rule rule = Rule::compile(journal_text(), kJournalMetrics);
  const RuleVerdict verdict =
      rule.evaluate({{"sigma_arm", series(kAlpha, {0.0268, 0.034, 0.042, 0.049, 0.0563})},
                     {"sigma_gamma", series(kAlpha, {0.0262, 0.033, 0.040, 0.046, 0.0519})}});
  EXPECT_EQ(verdict.decision, Decision::kBroken) << verdict.reason;
  EXPECT_DOUBLE_EQ(verdict.lets.at("arm_gain"), 0.0563 / 0.0268);
  EXPECT_DOUBLE_EQ(verdict.lets.at("gamma_gain"), 0.0519 / 0.0262);
}

TEST(Rule, JournalRuleConfirmsWhenGammaStaysFlat) {
  const Rule rule = Rule::compile(journal_text(), kJournalMetrics);
  const RuleVerdict verdict =
      rule.evaluate({{"sigma_arm", series(kAlpha, {0.0268, 0.034, 0.042, 0.049, 0.0563})},
                     {"sigma_gamma", series(kAlpha, {0.0262, 0.027, 0.026, 0.0265, 0.0270})}});
  EXPECT_EQ(verdict.decision, Decision::kConfirmed) << verdict.reason;
}

TEST(Rule, NeitherBranchHoldingIsInconclusive) {
  const Rule rule = Rule::compile(journal_text(), kJournalMetrics);
  // The arm does not rise, so the premise of both branches fails.
  const RuleVerdict verdict =
      rule.evaluate({{"sigma_arm", series(kAlpha, {0.03, 0.03, 0.03, 0.03, 0.03})},
                     {"sigma_gamma", series(kAlpha, {0.02, 0.02, 0.02, 0.02, 0.02})}});
  EXPECT_EQ(verdict.decision, Decision::kInconclusive);
  EXPECT_EQ(verdict.reason, "neither branch holds");
}

TEST(Rule, BothBranchesHoldingIsInconclusive) {
  const Rule rule = Rule::compile({{}, "k > 1", "k > 2"}, {{"k", MetricKind::kScalar}});
  const RuleVerdict verdict = rule.evaluate({{"k", 3.0}});
  EXPECT_EQ(verdict.decision, Decision::kInconclusive);
  EXPECT_EQ(verdict.reason, "both branches hold");
}

TEST(Rule, MissingMetricIsInconclusiveWithItsName) {
  const Rule rule = Rule::compile(journal_text(), kJournalMetrics);
  const RuleVerdict verdict =
      rule.evaluate({{"sigma_arm", series(kAlpha, {0.0268, 0.034, 0.042, 0.049, 0.0563})}});
  EXPECT_EQ(verdict.decision, Decision::kInconclusive);
  EXPECT_EQ(verdict.reason, "undefined: metric sigma_gamma is missing");
  // The let that could be computed is still reported.
  EXPECT_DOUBLE_EQ(verdict.lets.at("arm_gain"), 0.0563 / 0.0268);
  EXPECT_EQ(verdict.lets.count("gamma_gain"), 0u);
}

TEST(Rule, NaNNeverConfirms) {
  const Rule rule = Rule::compile(toy_text(), kToyMetrics);
  const RuleVerdict verdict =
      rule.evaluate({{"y", series({1, 2}, {1.0, std::numeric_limits<double>::quiet_NaN()})}});
  EXPECT_EQ(verdict.decision, Decision::kInconclusive);
  EXPECT_EQ(verdict.reason, "undefined: metric y has y[1] NaN");
}

TEST(Rule, DeterminedBranchDoesNotNeedAnUndefinedOperand) {
  // broken = "false && undefined" is false, so the confirmed branch decides.
  const Rule rule = Rule::compile({{}, "k > 1", "k < 0 && first(e) > 0"},
                                  {{"k", MetricKind::kScalar}, {"e", MetricKind::kSeries}});
  const RuleVerdict verdict = rule.evaluate({{"k", 2.0}});
  EXPECT_EQ(verdict.decision, Decision::kConfirmed) << verdict.reason;
}

TEST(Rule, LetsMayReferToEarlierLets) {
  const Rule rule =
      Rule::compile({{{"g", "ratio(y)"}, {"h", "g * 2"}}, "h > 4", "h <= 4"}, kToyMetrics);
  const RuleVerdict verdict = rule.evaluate({{"y", series({1, 2}, {1.0, 2.5})}});
  EXPECT_EQ(verdict.decision, Decision::kConfirmed);
  EXPECT_DOUBLE_EQ(verdict.lets.at("h"), 5.0);
}

TEST(Rule, SeriesLetsAreUsableButNotReportedAsScalars) {
  const Rule rule = Rule::compile({{{"haircut", "sigma_gamma / sigma_arm"}},
                                   "spread(haircut) <= 0.05",
                                   "spread(haircut) > 0.05"},
                                  kJournalMetrics);
  const RuleVerdict verdict = rule.evaluate(
      {{"sigma_arm", series({1, 2}, {1.0, 2.0})}, {"sigma_gamma", series({1, 2}, {0.74, 1.48})}});
  EXPECT_EQ(verdict.decision, Decision::kConfirmed) << verdict.reason;
  EXPECT_TRUE(verdict.lets.empty());
}

TEST(RuleCompile, SyntaxErrorNamesTheBranch) {
  RuleText text = toy_text();
  text.confirmed = "gain >= 2 &&";
  EXPECT_EQ(compile_error(text, kToyMetrics),
            "rule.confirmed:13: expected an expression after '&&', found end of input");
}

TEST(RuleCompile, UnknownNameInALetNamesTheLet) {
  RuleText text = toy_text();
  text.let[0].second = "last(yy) / first(y)";
  EXPECT_EQ(compile_error(text, kToyMetrics),
            "rule.let.gain:6: unknown name 'yy'; did you mean 'y'? (metrics: y; lets: none)");
}

TEST(RuleCompile, LetCannotReferToALaterLet) {
  const RuleText text = {{{"a", "b + 1"}, {"b", "ratio(y)"}}, "a > 1", "a <= 1"};
  EXPECT_EQ(compile_error(text, kToyMetrics),
            "rule.let.a:1: unknown name 'b' (metrics: y; lets: none)");
}

TEST(RuleCompile, BranchMustBeBoolean) {
  RuleText text = toy_text();
  text.broken = "gain - 2";
  EXPECT_EQ(compile_error(text, kToyMetrics),
            "rule.broken:1: expected a boolean expression, found a scalar");
}

TEST(RuleCompile, LetNameMustBeAnIdentifier) {
  const RuleText text = {{{"2x", "ratio(y)"}}, "1 > 0", "1 < 0"};
  EXPECT_EQ(compile_error(text, kToyMetrics),
            "rule.let.2x:1: expected a let name (letters, digits, '_'), found '2x'");
}

TEST(RuleCompile, LetNameMustNotBeAMetric) {
  const RuleText text = {{{"y", "1"}}, "y > 0", "y < 0"};
  EXPECT_EQ(compile_error(text, kToyMetrics),
            "rule.let.y:1: expected a let name that is not a metric, found 'y'");
}

TEST(RuleCompile, LetNameMustBeUnique) {
  const RuleText text = {{{"g", "1"}, {"g", "2"}}, "g > 0", "g < 0"};
  EXPECT_EQ(compile_error(text, kToyMetrics),
            "rule.let.g:1: expected each let defined once, found 'g' again");
}

TEST(Condition, RefutesIfSeesTheRuleLets) {
  const Rule rule = Rule::compile(journal_text(), kJournalMetrics);
  const Condition refutes = Condition::compile("gamma_gain < 1.05", "skeptics[0].refutes_if",
                                               kJournalMetrics, rule.let_names());
  const MetricSet metrics = {{"sigma_arm", series({1, 2}, {1.0, 2.0})},
                             {"sigma_gamma", series({1, 2}, {1.0, 1.02})}};
  const Truth truth = rule.evaluate(refutes, metrics);
  ASSERT_TRUE(truth.value.has_value()) << truth.reason;
  EXPECT_TRUE(*truth.value);
  EXPECT_EQ(refutes.text(), "gamma_gain < 1.05");
}

TEST(Condition, UnknownLetTypeIsCheckedAtRunTime) {
  const Rule rule = Rule::compile({{{"s", "2 * y"}}, "1 > 0", "1 < 0"}, kToyMetrics);
  const Condition condition =
      Condition::compile("s > 1", "skeptics[0].refutes_if", kToyMetrics, rule.let_names());
  const Truth truth = rule.evaluate(condition, {{"y", series({1, 2}, {1, 2})}});
  EXPECT_FALSE(truth.value.has_value());
  EXPECT_EQ(truth.reason, "s > 1: expected a scalar on the left of '>', found a series");
}

TEST(Condition, CompiledAgainstTheRuleCatchesTypeErrorsEarly) {
  const Rule rule = Rule::compile({{{"s", "2 * y"}}, "1 > 0", "1 < 0"}, kToyMetrics);
  try {
    rule.compile_condition("s > 1", "skeptics[0].refutes_if");
    FAIL() << "expected a RuleError";
  } catch (const RuleError& error) {
    EXPECT_STREQ(error.what(),
                 "skeptics[0].refutes_if:1: expected a scalar on the left of '>', found a series");
  }
}

TEST(Condition, UndefinedConditionCarriesTheReason) {
  const Rule rule = Rule::compile(toy_text(), kToyMetrics);
  const Condition condition =
      Condition::compile("gain > 3", "skeptics[0].refutes_if", kToyMetrics, rule.let_names());
  const Truth truth = rule.evaluate(condition, {});
  EXPECT_FALSE(truth.value.has_value());
  EXPECT_EQ(truth.reason, "metric y is missing");
}

TEST(Decision, PrintsInCapitals) {
  EXPECT_STREQ(to_string(Decision::kConfirmed), "CONFIRMED");
  EXPECT_STREQ(to_string(Decision::kBroken), "BROKEN");
  EXPECT_STREQ(to_string(Decision::kInconclusive), "INCONCLUSIVE");
}

}  // namespace
}  // namespace proofline::rules
