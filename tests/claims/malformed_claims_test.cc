// A table of malformed claim files, each with the exact one-line error expected.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "src/claims/claim.h"
#include "src/common/error.h"
#include "src/rules/rule.h"
#include "tests/claims/temp_directory.h"

namespace proofline::claims {
namespace {

using nlohmann::json;

// docs/design.md §4's smallest complete example, with a skeptic so that skeptic keys can be broken
// too.
json base_document() {
  return json::parse(R"json({
    "id": "toy-growth",
    "title": "Toy growth",
    "statement": "y at least doubles over the sweep",
    "metrics": {"y": "series"},
    "rule": {"let": {"gain": "last(y) / first(y)"}, "confirmed": "gain >= 2", "broken": "gain < 2"},
    "rebuilds": [{"agent": "./toy-agent.sh", "params": {"k": 2}}],
    "skeptics": [{"agent": "skeptic-x", "params": {}, "refutes_if": "gain < 1"}],
    "quorum": 1
  })json");
}

struct Case {
  std::string name;
  std::string text;      // the file's contents
  std::string expected;  // the message after "FILE"
};

Case edited(const std::string& name, const std::function<void(json&)>& edit,
            const std::string& expected) {
  json document = base_document();
  edit(document);
  return {name, document.dump(2), expected};
}

const std::string kKeys =
    "id, title, statement, origin, depends_on, study, metrics, rule, rebuilds, skeptics, quorum, "
    "inputs, report, explained_by, prior_knowledge";
const std::string kIdShape =
    "expected a claim id of lower-case letters, digits and '-' (not starting with '-'), found ";

std::vector<Case> cases() {
  return {
      // the document's shape
      {"top_level_array", "[]", ": $: expected an object, found an array"},
      edited(
          "unknown_top_key", [](json& d) { d["quorom"] = 1; },
          ": $.quorom: expected one of the keys " + kKeys + ", found an unknown key \"quorom\""),
      edited(
          "missing_id", [](json& d) { d.erase("id"); },
          ": $: expected the key \"id\", found no such key"),
      edited(
          "id_number", [](json& d) { d["id"] = 7; }, ": $.id: expected a string, found an integer"),
      edited(
          "id_upper_case", [](json& d) { d["id"] = "Toy"; }, ": $.id: " + kIdShape + "\"Toy\""),
      edited(
          "id_leading_dash", [](json& d) { d["id"] = "-toy"; }, ": $.id: " + kIdShape + "\"-toy\""),
      edited(
          "title_empty", [](json& d) { d["title"] = ""; },
          ": $.title: expected a non-empty string, found an empty string"),
      edited(
          "statement_missing", [](json& d) { d.erase("statement"); },
          ": $: expected the key \"statement\", found no such key"),
      edited(
          "origin_number", [](json& d) { d["origin"] = 3.5; },
          ": $.origin: expected a string, found a number"),
      edited(
          "study_array", [](json& d) { d["study"] = json::array(); },
          ": $.study: expected an object, found an array"),
      // depends_on
      edited(
          "depends_on_string", [](json& d) { d["depends_on"] = "other"; },
          ": $.depends_on: expected an array of claim ids, found a string"),
      edited(
          "depends_on_bad_id",
          [](json& d) {
            d["depends_on"] = {"ok", "Not_ok"};
          },
          ": $.depends_on[1]: " + kIdShape + "\"Not_ok\""),
      edited(
          "depends_on_itself", [](json& d) { d["depends_on"] = {"toy-growth"}; },
          ": $.depends_on[0]: expected another claim's id, found the claim's own id"),
      edited(
          "depends_on_twice",
          [](json& d) {
            d["depends_on"] = {"a", "a"};
          },
          ": $.depends_on[1]: expected each id once, found \"a\" again"),
      // metrics
      edited(
          "metrics_missing", [](json& d) { d.erase("metrics"); },
          ": $: expected the key \"metrics\", found no such key"),
      edited(
          "metrics_array", [](json& d) { d["metrics"] = {"y"}; },
          ": $.metrics: expected an object, found an array"),
      edited(
          "metrics_empty", [](json& d) { d["metrics"] = json::object(); },
          ": $.metrics: expected at least one metric, found an empty object"),
      edited(
          "metric_kind_unknown", [](json& d) { d["metrics"]["y"] = "vector"; },
          ": $.metrics.y: expected \"scalar\" or \"series\", found \"vector\""),
      edited(
          "metric_kind_not_string", [](json& d) { d["metrics"]["y"] = 1; },
          ": $.metrics.y: expected a string, found an integer"),
      edited(
          "metric_name_with_dash", [](json& d) { d["metrics"]["sigma-arm"] = "scalar"; },
          ": $.metrics.sigma-arm: expected a metric name made of letters, digits and '_' (not "
          "starting with a digit), found \"sigma-arm\""),
      edited(
          "metric_named_like_function", [](json& d) { d["metrics"]["max"] = "scalar"; },
          ": $.metrics.max: expected a metric name that is not a built-in function, found "
          "\"max\""),
      // rule shape
      edited(
          "rule_unknown_key", [](json& d) { d["rule"]["confimed"] = "gain > 3"; },
          ": $.rule.confimed: expected one of the keys let, confirmed, broken, found an unknown "
          "key \"confimed\""),
      edited(
          "rule_not_object", [](json& d) { d["rule"] = "gain >= 2"; },
          ": $.rule: expected an object, found a string"),
      edited(
          "rule_confirmed_number", [](json& d) { d["rule"]["confirmed"] = 2.5; },
          ": $.rule.confirmed: expected a string, found a number"),
      edited(
          "rule_broken_missing", [](json& d) { d["rule"].erase("broken"); },
          ": $.rule: expected the key \"broken\", found no such key"),
      edited(
          "rule_confirmed_empty", [](json& d) { d["rule"]["confirmed"] = ""; },
          ": $.rule.confirmed: expected a non-empty string, found an empty string"),
      edited(
          "let_array", [](json& d) { d["rule"]["let"] = {"gain"}; },
          ": $.rule.let: expected an object, found an array"),
      edited(
          "let_value_number", [](json& d) { d["rule"]["let"]["gain"] = 2; },
          ": $.rule.let.gain: expected a string, found an integer"),
      edited(
          "let_shadows_metric", [](json& d) { d["rule"]["let"]["y"] = "first(y)"; },
          ": $.rule.let.y: expected a let name that is not a metric, found the metric \"y\""),
      edited(
          "let_cycle",
          [](json& d) {
            d["rule"]["let"]["a"] = "b + 1";
            d["rule"]["let"]["b"] = "a * 2";
          },
          ": $.rule.let.a: expected a definition that does not depend on itself, found the "
          "cycle a -> b -> a"),
      edited(
          "let_refers_to_itself", [](json& d) { d["rule"]["let"]["gain"] = "gain + 1"; },
          ": $.rule.let.gain: expected a definition that does not depend on itself, found the "
          "cycle gain -> gain"),
      // rosters
      edited(
          "rebuilds_empty", [](json& d) { d["rebuilds"] = json::array(); },
          ": $.rebuilds: expected at least one rebuild agent, found an empty array"),
      edited(
          "rebuilds_object",
          [](json& d) {
            d["rebuilds"] = {{"agent", "x"}};
          },
          ": $.rebuilds: expected an array of agents, found an object"),
      edited(
          "rebuild_is_string", [](json& d) { d["rebuilds"][0] = "./toy-agent.sh"; },
          ": $.rebuilds[0]: expected an object, found a string"),
      edited(
          "rebuild_unknown_key", [](json& d) { d["rebuilds"][0]["param"] = json::object(); },
          ": $.rebuilds[0].param: expected one of the keys agent, params, inputs, found an unknown "
          "key "
          "\"param\""),
      edited(
          "rebuild_with_refutes_if", [](json& d) { d["rebuilds"][0]["refutes_if"] = "gain < 1"; },
          ": $.rebuilds[0].refutes_if: expected one of the keys agent, params, inputs, found an "
          "unknown "
          "key \"refutes_if\""),
      edited(
          "rebuild_agent_missing", [](json& d) { d["rebuilds"][0].erase("agent"); },
          ": $.rebuilds[0]: expected the key \"agent\", found no such key"),
      edited(
          "rebuild_agent_name_with_space", [](json& d) { d["rebuilds"][0]["agent"] = "my agent"; },
          ": $.rebuilds[0].agent: expected a built agent's name (letters, digits, '.', '_', '-') "
          "or a path containing '/' such as \"./my-agent\", found \"my agent\""),
      edited(
          "rebuild_params_array",
          [](json& d) {
            d["rebuilds"][0]["params"] = {1, 2};
          },
          ": $.rebuilds[0].params: expected an object, found an array"),
      edited(
          "skeptics_missing", [](json& d) { d.erase("skeptics"); },
          ": $: expected the key \"skeptics\", found no such key"),
      edited(
          "skeptic_unknown_key", [](json& d) { d["skeptics"][0]["refute_if"] = "gain < 1"; },
          ": $.skeptics[0].refute_if: expected one of the keys agent, params, refutes_if, inputs, "
          "found "
          "an unknown key \"refute_if\""),
      edited(
          "skeptic_refutes_if_boolean", [](json& d) { d["skeptics"][0]["refutes_if"] = true; },
          ": $.skeptics[0].refutes_if: expected a string, found a boolean"),
      // explained_by: other claims' ids (registration checks that they are registered)
      edited(
          "explained_by_string", [](json& d) { d["explained_by"] = "jvbar-ceiling"; },
          ": $.explained_by: expected an array of claim ids, found a string"),
      edited(
          "explained_by_own_id", [](json& d) { d["explained_by"] = {"toy-growth"}; },
          ": $.explained_by[0]: expected another claim's id, found the claim's own id"),
      edited(
          "explained_by_twice",
          [](json& d) {
            d["explained_by"] = {"a", "b", "a"};
          },
          ": $.explained_by[2]: expected each id once, found \"a\" again"),
      edited(
          "explained_by_bad_id", [](json& d) { d["explained_by"] = {"Mech"}; },
          ": $.explained_by[0]: " + kIdShape + "\"Mech\""),
      // prior_knowledge: {results_seen, what}
      edited(
          "prior_knowledge_boolean", [](json& d) { d["prior_knowledge"] = true; },
          ": $.prior_knowledge: expected an object, found a boolean"),
      edited(
          "prior_knowledge_without_results_seen",
          [](json& d) {
            d["prior_knowledge"] = {{"what", "nothing"}};
          },
          ": $.prior_knowledge: expected the key \"results_seen\", found no such key"),
      edited(
          "prior_knowledge_results_seen_string",
          [](json& d) {
            d["prior_knowledge"] = {{"results_seen", "no"}};
          },
          ": $.prior_knowledge.results_seen: expected true or false, found a string"),
      edited(
          "prior_knowledge_seen_without_what",
          [](json& d) {
            d["prior_knowledge"] = {{"results_seen", true}};
          },
          ": $.prior_knowledge: expected \"what\" saying which results were seen (results_seen "
          "is true), found none"),
      edited(
          "prior_knowledge_empty_what",
          [](json& d) {
            d["prior_knowledge"] = {{"results_seen", false}, {"what", ""}};
          },
          ": $.prior_knowledge.what: expected a non-empty string, found an empty string"),
      edited(
          "prior_knowledge_unknown_key",
          [](json& d) {
            d["prior_knowledge"] = {{"results_seen", false}, {"when", "x"}};
          },
          ": $.prior_knowledge.when: expected one of the keys results_seen, what, found an "
          "unknown key \"when\""),
      // quorum
      edited(
          "quorum_zero", [](json& d) { d["quorum"] = 0; },
          ": $.quorum: expected an integer from 1 to 1 (the number of rebuilds), found 0"),
      edited(
          "quorum_above_rebuilds", [](json& d) { d["quorum"] = 2; },
          ": $.quorum: expected an integer from 1 to 1 (the number of rebuilds), found 2"),
      edited(
          "quorum_negative", [](json& d) { d["quorum"] = -1; },
          ": $.quorum: expected an integer from 1 to 1 (the number of rebuilds), found -1"),
      edited(
          "quorum_fraction", [](json& d) { d["quorum"] = 1.0; },
          ": $.quorum: expected an integer from 1 to 1 (the number of rebuilds), found a number"),
      edited(
          "quorum_string", [](json& d) { d["quorum"] = "1"; },
          ": $.quorum: expected an integer from 1 to 1 (the number of rebuilds), found a string"),
  };
}

class MalformedClaim : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedClaim, IsRefusedWithTheExactMessage) {
  testing::TempDirectory directory;
  const std::string path = directory.write(GetParam().name + ".json", GetParam().text);
  try {
    load_claim_file(path);
    FAIL() << "accepted:\n" << GetParam().text;
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), path + GetParam().expected);
  }
}

INSTANTIATE_TEST_SUITE_P(Table, MalformedClaim, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.name;
                         });

TEST(MalformedClaimTable, HoldsAtLeastThirtyCases) { EXPECT_GE(cases().size(), 30u); }

// Syntax errors are diagnosed by common/json_file.h; the loader must pass them on
// naming the file, the line and what was found there.
struct SyntaxCase {
  std::string name;
  std::string text;
  int line;
  std::string found;  // the end of the message
};

class MalformedSyntax : public ::testing::TestWithParam<SyntaxCase> {};

TEST_P(MalformedSyntax, NamesFileLineAndWhatWasFound) {
  testing::TempDirectory directory;
  const std::string path = directory.write(GetParam().name + ".json", GetParam().text);
  try {
    load_claim_file(path);
    FAIL() << "accepted:\n" << GetParam().text;
  } catch (const InputError& error) {
    const std::string message = error.what();
    const std::string prefix = path + ":" + std::to_string(GetParam().line) + ":";
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
    const std::string suffix = ", found " + GetParam().found;
    ASSERT_GE(message.size(), suffix.size()) << message;
    EXPECT_EQ(message.substr(message.size() - suffix.size()), suffix) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, MalformedSyntax,
    ::testing::Values(SyntaxCase{"trailing_comma", "{\"id\": \"x\",}", 1, "'}'"},
                      SyntaxCase{"missing_colon", "{\n  \"id\" \"x\"\n}", 2, "'\"'"},
                      SyntaxCase{"unterminated_object", "{\"id\": \"x\"", 1, "end of input"},
                      SyntaxCase{"empty_file", "", 1, "end of input"},
                      SyntaxCase{"error_on_line_four",
                                 "{\n\"id\": \"x\",\n\"title\": \"t\"\n\"statement\": 1}", 4,
                                 "'\"'"}),
    [](const ::testing::TestParamInfo<SyntaxCase>& info) { return info.param.name; });

// Rule errors: the rules library's own diagnosis, placed at the claim file's JSON path.
struct RuleCase {
  std::string name;
  std::function<void(json&)> edit;
  std::string where;  // what the rules library names the expression
  int column;         // where the mistake is, counted by hand
};

std::string rule_error_of(const rules::RuleText& text, const rules::MetricDeclarations& metrics,
                          const std::string& where, int column) {
  try {
    rules::Rule::compile(text, metrics);
  } catch (const rules::RuleError& error) {
    EXPECT_EQ(error.where(), where);
    EXPECT_EQ(error.column(), column);
    return "$." + error.where() + ":" + std::to_string(error.column()) + ": " + error.detail();
  }
  ADD_FAILURE() << "the rule compiled";
  return "";
}

TEST(MalformedRule, UnknownNameInConfirmedIsPlacedAtItsColumn) {
  json document = base_document();
  document["rule"]["confirmed"] = "gain >= 2 && gian > 0";
  testing::TempDirectory directory;
  const std::string path = directory.write("c.json", document.dump());
  const std::string expected =
      rule_error_of({{{"gain", "last(y) / first(y)"}}, "gain >= 2 && gian > 0", "gain < 2"},
                    {{"y", rules::MetricKind::kSeries}}, "rule.confirmed", 14);
  try {
    load_claim_file(path);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), path + ": " + expected);
  }
}

TEST(MalformedRule, UnknownFunctionInALetIsPlacedAtItsColumn) {
  json document = base_document();
  document["rule"]["let"]["gain"] = "lst(y) / first(y)";
  testing::TempDirectory directory;
  const std::string path = directory.write("c.json", document.dump());
  const std::string expected =
      rule_error_of({{{"gain", "lst(y) / first(y)"}}, "gain >= 2", "gain < 2"},
                    {{"y", rules::MetricKind::kSeries}}, "rule.let.gain", 1);
  try {
    load_claim_file(path);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), path + ": " + expected);
  }
}

TEST(MalformedRule, SyntaxErrorInBrokenIsPlacedAtTheEnd) {
  json document = base_document();
  document["rule"]["broken"] = "gain <";
  testing::TempDirectory directory;
  const std::string path = directory.write("c.json", document.dump());
  const std::string expected =
      rule_error_of({{{"gain", "last(y) / first(y)"}}, "gain >= 2", "gain <"},
                    {{"y", rules::MetricKind::kSeries}}, "rule.broken", 7);
  try {
    load_claim_file(path);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), path + ": " + expected);
  }
}

TEST(MalformedRule, SkepticRefutesIfWithAnUnknownNameNamesTheSkeptic) {
  json document = base_document();
  document["skeptics"][0]["refutes_if"] = "gain < 1 || bogus";
  testing::TempDirectory directory;
  const std::string path = directory.write("c.json", document.dump());
  try {
    load_claim_file(path);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(path + ": $.skeptics[0].refutes_if:13: ", 0), 0u)
        << error.what();
  }
}

}  // namespace
}  // namespace proofline::claims
