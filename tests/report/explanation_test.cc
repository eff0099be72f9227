// The words CLAIMS.md uses to explain a verdict, and the CI gate on statuses.
#include "src/report/explanation.h"

#include <gtest/gtest.h>

#include "src/common/error.h"
#include "src/report/gating.h"

namespace proofline::report {
namespace {

TEST(Explanation, SignedNumbersHaveThreeDigitsAndNoSignOnZero) {
  EXPECT_EQ(signed_number(2.03 - 1.2), "+0.83");
  EXPECT_EQ(signed_number(-0.5), "−0.5");
  EXPECT_EQ(signed_number(-0.0), "0");
  EXPECT_EQ(signed_number(1e-320), "+1e-320");
  EXPECT_EQ(plain_number(-0.0), "0");
}

TEST(Explanation, ComparisonTextOmitsTheValueOfALiteral) {
  rules::Comparison c;
  c.left = "arm_gain";
  c.op = ">=";
  c.right = "1.2";
  c.left_value = 2.03;
  c.right_value = 1.2;
  c.margin = 2.03 - 1.2;
  EXPECT_EQ(comparison_text(c), "arm_gain = 2.03 ≥ 1.2 (+0.83)");
}

TEST(Explanation, VariantsSummaryCountsTheMostCommonVerdictFirst) {
  claims::VerdictRecord record;
  for (const char* verdict : {"INCONCLUSIVE", "BROKEN", "BROKEN"}) {
    claims::VariantRecord variant;
    variant.verdict = *claims::parse_verdict(verdict);
    record.variants.push_back(variant);
  }
  EXPECT_EQ(variants_summary(record), "2/3 variants BROKEN, 1 INCONCLUSIVE");
}

TEST(Explanation, NotReportedKeepsOnlyMetricsTheRuleReads) {
  const std::string reason = "undefined: metric y is missing (not reported: extra, y)";
  EXPECT_EQ(needed_reason(reason, {"y"}), "undefined: metric y is missing (not reported: y)");
  EXPECT_EQ(needed_reason("confirmed holds (not reported: extra)", {"y"}), "confirmed holds");
  EXPECT_EQ(needed_reason("confirmed holds", {"y"}), "confirmed holds");
}

TEST(Gating, StaleIsAStateOfItsOwnBesideTheStatus) {
  ClaimStatus status;
  status.status = claims::ClaimState::kBroken;
  status.stale = true;
  EXPECT_EQ(failed_states(status, parse_gate({"BROKEN", "STALE"})),
            (std::vector<std::string>{"BROKEN", "STALE"}));
  EXPECT_TRUE(failed_states(status, parse_gate({"CONTESTED"})).empty());
  EXPECT_THROW(parse_gate({"BROKE"}), InputError);
}

}  // namespace
}  // namespace proofline::report
