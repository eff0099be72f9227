#include "src/common/canonical_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace proofline {
namespace {

TEST(CanonicalJson, SortsKeysAndDropsWhiteSpace) {
  const auto document = nlohmann::json::parse(R"({ "b" : [1, 2], "a" : {"z": true, "y": null} })");
  EXPECT_EQ(canonical_json(document), R"({"a":{"y":null,"z":true},"b":[1,2]})");
}

TEST(CanonicalJson, KeyOrderInTheSourceDoesNotChangeTheBytes) {
  EXPECT_EQ(canonical_json(nlohmann::json::parse(R"({"x":1,"y":2})")),
            canonical_json(nlohmann::json::parse(R"({"y":2,"x":1})")));
}

TEST(CanonicalJson, DoublesRoundTripExactly) {
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> exponent(-300, 300);
  for (int i = 0; i < 10000; ++i) {
    const double value = std::pow(10.0, exponent(random)) * (i % 2 ? -1 : 1);
    const std::string text = canonical_json(nlohmann::json(value));
    EXPECT_EQ(nlohmann::json::parse(text).get<double>(), value) << text;
  }
}

TEST(CanonicalJson, RefusesNonFiniteNumbersNamingThePath) {
  nlohmann::json document = {{"metrics", {{"y", {1.0, std::nan("")}}}}};
  try {
    canonical_json(document);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("$.metrics.y[1]"), std::string::npos) << error.what();
  }
  EXPECT_THROW(canonical_json(nlohmann::json(std::numeric_limits<double>::infinity())),
               std::invalid_argument);
}

TEST(CanonicalJson, KeepsUtf8AndRefusesInvalidUtf8) {
  EXPECT_EQ(canonical_json(nlohmann::json("σ_min(Γ)")), "\"σ_min(Γ)\"");
  EXPECT_THROW(canonical_json(nlohmann::json(std::string("\xff\xfe"))), std::invalid_argument);
}

// identical_json may say true only where the canonical bytes agree: checked against
// canonical_json itself on pairs that agree and pairs that differ in one value.
TEST(IdenticalJson, TrueOnlyWhereTheCanonicalBytesAgree) {
  const nlohmann::json claim = nlohmann::json::parse(
      R"({"id": "c", "quorum": 1, "study": {"alpha": 0.5, "k": [1, 2.5, -3]},
          "rule": {"confirmed": "x >= 2"}, "flag": true, "none": null})");
  EXPECT_TRUE(identical_json(claim, nlohmann::json::parse(claim.dump(2))));
  EXPECT_EQ(canonical_json(claim), canonical_json(nlohmann::json::parse(claim.dump(2))));
  const std::vector<std::pair<nlohmann::json, nlohmann::json>> differing = {
      {nlohmann::json::parse("1"), nlohmann::json::parse("1.0")},  // equal by operator==
      {nlohmann::json(0.0), nlohmann::json(-0.0)},                 // equal by operator==
      {nlohmann::json::parse("[1, 2]"), nlohmann::json::parse("[2, 1]")},
      {nlohmann::json::parse(R"({"a": 1})"), nlohmann::json::parse(R"({"b": 1})")},
      {nlohmann::json::parse(R"({"a": 1})"), nlohmann::json::parse(R"({"a": 1, "b": 2})")},
      {nlohmann::json::parse(R"({"a": {"b": "x"}})"),
       nlohmann::json::parse(R"({"a": {"b": "y"}})")},
      {nlohmann::json(nullptr), nlohmann::json(false)},
  };
  for (const auto& [a, b] : differing) {
    EXPECT_FALSE(identical_json(a, b)) << a.dump() << " / " << b.dump();
    if (a == b) continue;  // operator== and the canonical form disagree only on numbers
    EXPECT_NE(canonical_json(a), canonical_json(b)) << a.dump() << " / " << b.dump();
  }
  // 1 and 1.0 are the same to operator== but not to the canonical form.
  EXPECT_NE(canonical_json(nlohmann::json::parse("1")),
            canonical_json(nlohmann::json::parse("1.0")));
}

TEST(CanonicalJson, AStringAppendedIsItsCanonicalJson) {
  for (const std::string& text :
       std::vector<std::string>{"", "plain ascii 0-9 /", "quote \" backslash \\", "tab\t\n\x01",
                                "\x7f", "é ü 漢", std::string("nul\0in", 6)}) {
    std::string out = "x";
    append_canonical_string(text, &out);
    EXPECT_EQ(out, "x" + canonical_json(nlohmann::json(text))) << text;
  }
  std::string out;
  EXPECT_THROW(append_canonical_string("\xff", &out), std::invalid_argument);
}

}  // namespace
}  // namespace proofline
