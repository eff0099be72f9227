// The words CLAIMS.md uses to explain a verdict, and the CI gate on statuses.
#include "src/report/explanation.h"

#include <gtest/gtest.h>

#include "src/claims/claim_registry.h"
#include "src/common/canonical_json.h"
#include "src/common/error.h"
#include "src/common/sha256.h"
#include "src/report/gating.h"
#include "tests/support/toy_claim.h"

namespace proofline::report {
namespace {

// A registered version whose frozen rule text no longer compiles has no rule to show
// (CLAIMS.md says so), and only that: the same version with a rule that compiles
// gives the rule the claim loader compiles from the same text.
TEST(Explanation, RuleOfAVersionIsEmptyOnlyWhenItsFrozenRuleDoesNotCompile) {
  claims::RegisteredClaim claim;
  claim.id = "toy";
  claims::RegisteredVersion version;
  version.document = test_support::toy_claim_document("toy");
  version.document["rebuilds"].push_back({{"agent", "./toy-agent.sh"}});
  version.hash = sha256_hex(canonical_json(version.document));
  version.source_path = "/nonexistent/toy.json";
  const std::optional<rules::Rule> compiled = rule_of(claim, version);
  ASSERT_TRUE(compiled.has_value());
  EXPECT_EQ(compiled->text().confirmed, "gain >= 2");

  version.document["rule"]["confirmed"] = "gain >=";
  version.hash = sha256_hex(canonical_json(version.document));
  EXPECT_THROW(claims::claim_from_registered(claim, version), InputError);
  EXPECT_FALSE(rule_of(claim, version).has_value());
}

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
