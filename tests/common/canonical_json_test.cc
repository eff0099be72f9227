#include "src/common/canonical_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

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

}  // namespace
}  // namespace proofline
