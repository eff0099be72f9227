#include "src/orchestrator/protocol.h"

#include <gtest/gtest.h>

#include <cmath>

namespace proofline::orchestrator {
namespace {

using rules::MetricKind;

const rules::MetricDeclarations kToyMetrics = {{"y", MetricKind::kSeries}};
const rules::MetricDeclarations kScalarMetrics = {{"gain", MetricKind::kScalar},
                                                  {"y", MetricKind::kSeries}};

// The error message for `text`, or "" if it validates.
std::string error_of(const std::string& text,
                     const rules::MetricDeclarations& declared = kToyMetrics) {
  try {
    parse_result_document(text, declared);
  } catch (const ProtocolError& error) {
    return error.what();
  }
  return "";
}

const char* kToyDocument = R"({"protocol": 1, "agent": {"name": "toy", "version": "1"},
 "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, 2.5]}},
 "checks": []})";

TEST(ProtocolTest, AcceptsTheDesignToyResultDocument) {
  const ResultDocument result = parse_result_document(kToyDocument, kToyMetrics);
  EXPECT_EQ(result.protocol, 1);
  EXPECT_EQ(result.agent_name, "toy");
  EXPECT_EQ(result.agent_version, "1");
  const auto& y = std::get<rules::Series>(result.metrics.values.at("y"));
  EXPECT_EQ(y.x_name, "alpha");
  EXPECT_EQ(y.x, (std::vector<double>{1, 2}));
  EXPECT_EQ(y.y, (std::vector<double>{1.0, 2.5}));
  EXPECT_TRUE(result.metrics.missing.empty());
  EXPECT_TRUE(result.checks.empty());
  EXPECT_TRUE(result.variants.empty());
}

TEST(ProtocolTest, WrongTypeIsReportedWithItsJsonPath) {
  EXPECT_EQ(error_of(R"({"protocol": 1, "agent": {"name": "a", "version": "1"},
      "metrics": {"y": {"x_name": "alpha", "x": "1, 2", "y": [1]}}})"),
            "agent stdout: $.metrics.y.x: expected an array of numbers, found a string");
}

TEST(ProtocolTest, NullScalarBecomesNaN) {
  const ResultDocument result = parse_result_document(
      R"({"protocol": 1, "agent": {"name": "a", "version": "1"}, "metrics": {"gain": null}})",
      kScalarMetrics);
  EXPECT_TRUE(std::isnan(std::get<double>(result.metrics.values.at("gain"))));
  EXPECT_TRUE(result.metrics.json.at("gain").is_null());
}

TEST(ProtocolTest, NullSeriesValueBecomesNaN) {
  const ResultDocument result = parse_result_document(
      R"({"protocol": 1, "agent": {"name": "a", "version": "1"},
          "metrics": {"y": {"x_name": "alpha", "x": [1, 2], "y": [1.0, null]}}})",
      kToyMetrics);
  const auto& y = std::get<rules::Series>(result.metrics.values.at("y"));
  EXPECT_EQ(y.y[0], 1.0);
  EXPECT_TRUE(std::isnan(y.y[1]));
}

TEST(ProtocolTest, NullSeriesIsLeftForTheRuleToFindMissing) {
  const ResultDocument result = parse_result_document(
      R"({"protocol": 1, "agent": {"name": "a", "version": "1"}, "metrics": {"y": null}})",
      kToyMetrics);
  EXPECT_EQ(result.metrics.values.count("y"), 0u);
  EXPECT_TRUE(result.metrics.missing.empty());  // reported, as undefined
}

TEST(ProtocolTest, UndefinedXValueIsRefused) {
  EXPECT_EQ(error_of(R"({"protocol": 1, "agent": {"name": "a", "version": "1"},
      "metrics": {"y": {"x_name": "alpha", "x": [1, null], "y": [1, 2]}}})"),
            "agent stdout: $.metrics.y.x[1]: expected a number, found null (an x value cannot "
            "be undefined)");
}

TEST(ProtocolTest, MissingDeclaredMetricIsListedNotRefused) {
  const ResultDocument result = parse_result_document(
      R"({"protocol": 1, "agent": {"name": "a", "version": "1"}, "metrics": {"gain": 3}})",
      kScalarMetrics);
  EXPECT_EQ(result.metrics.missing, std::vector<std::string>{"y"});
  EXPECT_EQ(std::get<double>(result.metrics.values.at("gain")), 3.0);
}

TEST(ProtocolTest, UndeclaredMetricIsKeptButHiddenFromTheRule) {
  const ResultDocument result = parse_result_document(
      R"({"protocol": 1, "agent": {"name": "a", "version": "1"},
          "metrics": {"y": null, "extra": 4}})",
      kToyMetrics);
  EXPECT_EQ(result.metrics.values.count("extra"), 0u);
  EXPECT_EQ(result.metrics.json.at("extra"), 4);
}

TEST(ProtocolTest, ScalarForADeclaredSeriesIsRefused) {
  EXPECT_EQ(
      error_of(R"({"protocol": 1, "agent": {"name": "a", "version": "1"}, "metrics": {"y": 2}})"),
      "agent stdout: $.metrics.y: expected a series {x_name, x, y} or null (the claim declares y "
      "a series), found an integer");
}

TEST(ProtocolTest, SeriesOfUnequalLengthsIsRefused) {
  EXPECT_EQ(error_of(R"({"protocol": 1, "agent": {"name": "a", "version": "1"},
      "metrics": {"y": {"x_name": "alpha", "x": [1, 2, 3], "y": [1, 2]}}})"),
            "agent stdout: $.metrics.y: expected x and y of the same length, found 3 x values and "
            "2 y values");
}

TEST(ProtocolTest, NewerProtocolIsRefused) {
  EXPECT_EQ(error_of(R"({"protocol": 2, "whatever": true})"),
            "agent stdout: $.protocol: protocol 2 is newer than this Proofline reads (1)");
}

TEST(ProtocolTest, MissingProtocolIsRefused) {
  EXPECT_EQ(error_of(R"({"agent": {"name": "a", "version": "1"}, "metrics": {}})"),
            "agent stdout: $: expected the key \"protocol\", found no such key");
}

TEST(ProtocolTest, UnknownKeyIsRefused) {
  EXPECT_EQ(error_of(R"({"protocol": 1, "agent": {"name": "a", "version": "1"}, "metrics": {},
      "check": []})"),
            "agent stdout: $.check: expected one of the keys protocol, agent, metrics, variants, "
            "checks, notes, found an unknown key \"check\"");
}

TEST(ProtocolTest, EmptyOutputIsRefused) {
  EXPECT_EQ(error_of("  \n"), "agent stdout: empty (expected one JSON result document)");
}

TEST(ProtocolTest, GarbageIsRefusedWithLineAndColumn) {
  const std::string message = error_of("this is not json\n");
  EXPECT_EQ(message.rfind("agent stdout:1:", 0), 0u) << message;
}

TEST(ProtocolTest, SecondDocumentAfterTheFirstIsRefused) {
  const std::string message = error_of(std::string(kToyDocument) + "\n{}");
  EXPECT_EQ(message.rfind("agent stdout:4:1: ", 0), 0u) << message;
}

TEST(ProtocolTest, VariantsAndChecksAreRead) {
  const ResultDocument result = parse_result_document(
      R"({"protocol": 1, "agent": {"name": "s", "version": "2"}, "metrics": {},
          "variants": [{"label": "heavy", "params": {"base_mass": 50},
                        "metrics": {"y": {"x_name": "alpha", "x": [1], "y": [3]}}}],
          "checks": [{"name": "fidelity", "passed": false, "detail": "off"}],
          "notes": ["free", "form"]})",
      kToyMetrics);
  ASSERT_EQ(result.variants.size(), 1u);
  EXPECT_EQ(result.variants[0].label, "heavy");
  EXPECT_EQ(result.variants[0].params.at("base_mass"), 50);
  EXPECT_EQ(std::get<rules::Series>(result.variants[0].metrics.values.at("y")).y[0], 3.0);
  ASSERT_EQ(result.checks.size(), 1u);
  EXPECT_EQ(result.checks[0].name, "fidelity");
  EXPECT_FALSE(result.checks[0].passed);
  EXPECT_EQ(result.checks[0].detail, "off");
  EXPECT_EQ(result.notes, nlohmann::json({"free", "form"}));
  EXPECT_EQ(result.metrics.missing, std::vector<std::string>{"y"});
}

TEST(ProtocolTest, DuplicateVariantLabelIsRefused) {
  EXPECT_EQ(error_of(R"({"protocol": 1, "agent": {"name": "s", "version": "2"}, "metrics": {},
      "variants": [{"label": "a", "metrics": {}}, {"label": "a", "metrics": {}}]})"),
            "agent stdout: $.variants[1].label: duplicate variant label \"a\"");
}

TEST(ProtocolTest, CheckPassedMustBeABoolean) {
  EXPECT_EQ(error_of(R"({"protocol": 1, "agent": {"name": "s", "version": "2"}, "metrics": {},
      "checks": [{"name": "c", "passed": "yes"}]})"),
            "agent stdout: $.checks[0].passed: expected true or false, found a string");
}

TEST(ProtocolTest, InfiniteNumberInAParsedDocumentIsRefused) {
  nlohmann::json document = nlohmann::json::parse(kToyDocument);
  document["notes"] = {{"bad", std::numeric_limits<double>::infinity()}};
  try {
    result_from_json(document, kToyMetrics);
    FAIL() << "accepted an infinity";
  } catch (const ProtocolError& error) {
    EXPECT_EQ(std::string(error.what()),
              "agent stdout: $.notes.bad: expected a finite number, found infinity");
  }
}

}  // namespace
}  // namespace proofline::orchestrator
