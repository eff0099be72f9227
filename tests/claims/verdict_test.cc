// The typed vocabulary (claims/verdict.h) and the rule a Claim compiles once.

#include "src/claims/verdict.h"

#include <gtest/gtest.h>

#include "src/claims/claim.h"
#include "src/claims/verdict_record.h"
#include "src/common/input_error.h"

namespace proofline::claims {
namespace {

using nlohmann::json;

TEST(Verdict, EveryNameRoundTripsThroughJson) {
  for (Verdict v :
       {Verdict::kConfirmed, Verdict::kBroken, Verdict::kInconclusive, Verdict::kError}) {
    EXPECT_EQ(json(v).get<Verdict>(), v);
    EXPECT_EQ(parse_verdict(to_string(v)), v);
  }
  EXPECT_EQ(json(Verdict::kConfirmed), json("CONFIRMED"));  // the ledger's spelling
  EXPECT_EQ(json(Role::kSkeptic), json("skeptic"));
  EXPECT_EQ(json(ClaimState::kContested), json("CONTESTED"));
}

TEST(Verdict, AnUnknownNameIsRefusedAtTheJsonBoundary) {
  EXPECT_FALSE(parse_verdict("confirmed").has_value());  // names are case-sensitive
  EXPECT_THROW(json("SPLIT").get<Verdict>(), json::exception);
  EXPECT_THROW(json(3).get<Role>(), json::exception);
  EXPECT_THROW(json("rebuilds").get<Role>(), json::exception);
}

TEST(Verdict, OnlyDecisiveVerdictsHaveAnOpposite) {
  EXPECT_EQ(opposite_of(Verdict::kConfirmed), Verdict::kBroken);
  EXPECT_EQ(opposite_of(Verdict::kBroken), Verdict::kConfirmed);
  EXPECT_FALSE(opposite_of(Verdict::kInconclusive).has_value());
  EXPECT_FALSE(opposite_of(Verdict::kError).has_value());
}

TEST(Verdict, ARecordReadsBackWithItsTypedFields) {
  VerdictRecord record;
  record.role = Role::kSkeptic;
  record.verdict = Verdict::kBroken;
  const json stored = record;
  EXPECT_EQ(stored.at("role"), "skeptic");
  EXPECT_EQ(stored.at("verdict"), "BROKEN");
  const VerdictRecord back = stored.get<VerdictRecord>();
  EXPECT_EQ(back.role, Role::kSkeptic);
  EXPECT_EQ(back.verdict, Verdict::kBroken);
}

json claim_document() {
  // clang-format off
  return json::parse(R"json({
    "id": "c", "title": "t", "statement": "s",
    "metrics": {"y": "series"},
    "rule": {"let": {"gain": "last(y) / first(y)"}, "confirmed": "gain >= 2", "broken": "gain < 2"},
    "rebuilds": [{"agent": "rebuild-linear"}],
    "skeptics": [{"agent": "skeptic-a"}, {"agent": "skeptic-b", "refutes_if": "gain < 1.5"}],
    "quorum": 1})json");
  // clang-format on
}

TEST(CompiledRule, ALoadedClaimCarriesItsRuleAndRefutesIfCompiled) {
  const Claim claim = claim_from_document(claim_document(), "doc", "/");
  ASSERT_NE(claim.compiled, nullptr);
  EXPECT_EQ(claim.compiled->refutes_if_of(0), nullptr);  // skeptic-a declares none
  ASSERT_NE(claim.compiled->refutes_if_of(1), nullptr);
  // y from 1 to 1.2: gain 1.2, computed by hand: BROKEN (1.2 < 2) and refutes (1.2 < 1.5).
  const rules::MetricSet metrics{{"y", rules::Series{"alpha", {1, 2}, {1.0, 1.2}}}};
  EXPECT_EQ(claim.compiled->rule.evaluate(metrics).decision, rules::Decision::kBroken);
  const rules::Truth refutes =
      claim.compiled->rule.evaluate(*claim.compiled->refutes_if_of(1), metrics);
  ASSERT_TRUE(refutes.value.has_value()) << refutes.reason;
  EXPECT_TRUE(*refutes.value);
  const Claim copy = claim;  // copies share the one compiled rule
  EXPECT_EQ(copy.compiled.get(), claim.compiled.get());
}

TEST(CompiledRule, ARefutesIfIsTypeCheckedAgainstTheLetsTypes) {
  json document = claim_document();
  document["rule"]["let"]["curve"] = "y";                 // a series let
  document["skeptics"][1]["refutes_if"] = "curve < 1.5";  // a series compared as a scalar
  EXPECT_THROW(claim_from_document(document, "doc", "/"), InputError);
}

}  // namespace
}  // namespace proofline::claims
