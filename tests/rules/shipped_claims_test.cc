// Every rule shipped in claims/*.json compiles in this language, so a built-in
// that a shipped claim needs cannot go missing unnoticed. (The claim loader has
// its own tests; this reads only the rule and the metric kinds.)

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "src/rules/rule.h"
#include "tests/support/build_paths.h"

namespace proofline::rules {
namespace {

TEST(ShippedClaims, EveryRuleAndRefutesIfCompiles) {
  int claims = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::string(proofline::test_paths::source_dir()) + "/claims")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    std::ifstream in(entry.path());
    const nlohmann::json claim = nlohmann::json::parse(in);
    MetricDeclarations metrics;
    for (const auto& [name, kind] : claim.at("metrics").items()) {
      metrics[name] = kind == "series" ? MetricKind::kSeries : MetricKind::kScalar;
    }
    RuleText text;
    const nlohmann::json& rule = claim.at("rule");
    if (rule.contains("let")) {
      for (const auto& [name, definition] : rule.at("let").items()) {
        text.let.emplace_back(name, definition.get<std::string>());
      }
    }
    text.confirmed = rule.at("confirmed").get<std::string>();
    text.broken = rule.at("broken").get<std::string>();
    try {
      const Rule compiled = Rule::compile(text, metrics);
      for (const nlohmann::json& skeptic : claim.value("skeptics", nlohmann::json::array())) {
        if (skeptic.contains("refutes_if")) {
          compiled.compile_condition(skeptic.at("refutes_if").get<std::string>(),
                                     "skeptics.refutes_if");
        }
      }
    } catch (const RuleError& error) {
      ADD_FAILURE() << error.what();
    }
    ++claims;
  }
  EXPECT_GT(claims, 0);
}

}  // namespace
}  // namespace proofline::rules
