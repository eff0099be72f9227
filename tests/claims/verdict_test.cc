// The typed vocabulary (claims/verdict.h) and the rule a Claim compiles once.

#include "src/claims/verdict.h"

#include <gtest/gtest.h>

#include <string>
#include <typeinfo>
#include <vector>

#include "src/claims/claim.h"
#include "src/claims/verdict_record.h"
#include "src/common/error.h"
#include "tests/claims/sample_verdict.h"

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

// The typed fields keep the stored JSON forms exactly (null or an entry; true, false or
// null; null, "unconfined" or the sandbox's object), so old ledgers read as before.
TEST(VerdictRecord, TypedFieldsKeepTheirJsonForms) {
  const json stored = json::parse(R"({
      "verdict": "CONFIRMED", "rerun_of": 7, "refutes_if": false,
      "variants": [{"label": "a", "refutes_if": true}, {"label": "b", "refutes_if": null}],
      "provenance": {"confinement": {"landlock_abi": 7, "namespaces": ["user", "pid"]}}})");
  const VerdictRecord record = stored.get<VerdictRecord>();
  EXPECT_EQ(record.rerun_of, std::optional<std::uint64_t>(7));
  EXPECT_EQ(record.refutes_if, std::optional<bool>(false));
  EXPECT_EQ(record.variants[0].refutes_if, std::optional<bool>(true));
  EXPECT_FALSE(record.variants[1].refutes_if.has_value());
  ASSERT_TRUE(std::holds_alternative<SandboxDescription>(record.provenance.confinement));
  const json back = record;
  EXPECT_EQ(back["rerun_of"], 7);
  EXPECT_EQ(back["refutes_if"], false);
  EXPECT_EQ(back["variants"][1]["refutes_if"], nullptr);
  EXPECT_EQ(back["provenance"]["confinement"], stored["provenance"]["confinement"]);

  const VerdictRecord plain = json::parse(R"({"verdict": "BROKEN",
      "provenance": {"confinement": "unconfined"}})")
                                  .get<VerdictRecord>();
  EXPECT_FALSE(plain.rerun_of.has_value());
  EXPECT_TRUE(std::holds_alternative<Unconfined>(plain.provenance.confinement));
  EXPECT_EQ(json(plain)["rerun_of"], nullptr);
  EXPECT_EQ(json(plain)["provenance"]["confinement"], "unconfined");
  // Written before confinement existed: null, and null again when written back.
  const VerdictRecord old = json::parse(R"({"verdict": "BROKEN"})").get<VerdictRecord>();
  EXPECT_TRUE(std::holds_alternative<std::monostate>(old.provenance.confinement));
  EXPECT_EQ(json(old)["provenance"]["confinement"], nullptr);
  // Anything else is refused where payloads are parsed.
  EXPECT_THROW(json::parse(R"({"provenance": {"confinement": "sandboxed"}})").get<VerdictRecord>(),
               json::exception);
  EXPECT_THROW(json::parse(R"({"rerun_of": "7"})").get<VerdictRecord>(), json::exception);
}

// verdict_record_from against its definition, get<VerdictRecord>: the same record
// (compared through its JSON form), or an exception of the same type and text.
std::string read_as_get(const json& payload) {
  try {
    return json(payload.get<VerdictRecord>()).dump();
  } catch (const json::exception& error) {
    return std::string("threw ") + typeid(error).name() + ": " + error.what();
  }
}
std::string read_moving(json payload) {
  try {
    return json(verdict_record_from(std::move(payload))).dump();
  } catch (const json::exception& error) {
    return std::string("threw ") + typeid(error).name() + ": " + error.what();
  }
}

TEST(VerdictRecord, ARecordMovedOutOfItsPayloadIsTheOneGetReads) {
  const VerdictRecord full = testing::sample_verdict();
  const json stored = full;
  std::vector<json> payloads = {stored, json::object(), json::parse(R"({"verdict": "BROKEN"})")};
  // Each field missing in turn, then each of the wrong type in turn.
  for (const auto& [key, value] : stored.items()) {
    json without = stored;
    without.erase(key);
    payloads.push_back(without);
    json wrong = stored;
    wrong[key] = value.is_string() ? json(7) : json("seven");
    payloads.push_back(wrong);
  }
  for (const auto& [key, value] : stored["provenance"].items()) {
    json wrong = stored;
    wrong["provenance"][key] = value.is_string() ? json(7) : json("seven");
    payloads.push_back(wrong);
  }
  // Not an object, at the top or as the provenance; an unknown verdict name.
  for (const json& odd : {json(nullptr), json::array(), json("x"), json(3)}) {
    payloads.push_back(odd);
    json with = stored;
    with["provenance"] = odd;
    payloads.push_back(with);
  }
  json unknown = stored;
  unknown["verdict"] = "MAYBE";
  payloads.push_back(unknown);
  for (const json& payload : payloads) {
    EXPECT_EQ(read_moving(payload), read_as_get(payload)) << payload.dump();
  }
  EXPECT_EQ(read_moving(stored), stored.dump());
}

}  // namespace
}  // namespace proofline::claims
