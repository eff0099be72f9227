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

// A computing path (PROTOCOL §4) is validated and kept; it never reaches the rule.
TEST(ProtocolTest, ComputingPathIsReadAndChecked) {
  const ResultDocument result = parse_result_document(
      R"({"protocol": 1, "agent": {"name": "a", "version": "1", "computing_path": {
            "engine": "mujoco", "sampling": "grid of 9 + Brent", "aggregation": "max",
            "mass_law": "cubic", "standoff": "0.45 m", "sources": ["agents/a.cc"],
            "other": {"ik": "analytic"}}},
          "metrics": {"y": null}})",
      kToyMetrics);
  EXPECT_EQ(result.computing_path["engine"], "mujoco");
  EXPECT_EQ(result.computing_path["sources"], nlohmann::json({"agents/a.cc"}));
  EXPECT_EQ(result.computing_path["other"]["ik"], "analytic");
  // Optional: a document without it is valid and has none.
  EXPECT_TRUE(parse_result_document(kToyDocument, kToyMetrics).computing_path.is_null());

  const std::string head = R"({"protocol": 1, "metrics": {}, "agent": {"name": "a", "version": "1",
      "computing_path": )";
  EXPECT_EQ(error_of(head + R"({"engin": "x"}}})"),
            "agent stdout: $.agent.computing_path.engin: expected one of the keys engine, "
            "sampling, aggregation, mass_law, standoff, sources, other, found an unknown key "
            "\"engin\"");
  EXPECT_EQ(error_of(head + R"({"engine": ""}}})"),
            "agent stdout: $.agent.computing_path.engine: expected a non-empty string, found \"\"");
  EXPECT_EQ(error_of(head + R"({"sources": "a.cc"}}})"),
            "agent stdout: $.agent.computing_path.sources: expected an array of source file "
            "paths, found a string");
  EXPECT_EQ(error_of(head + R"({"other": {"ik": 3}}}})"),
            "agent stdout: $.agent.computing_path.other.ik: expected a string, found an integer");
}

// A scalar may carry its tolerance, a series its resolution (PROTOCOL §4 "Resolution");
// the rule sees the value, the judge the resolution.
TEST(ProtocolTest, ToleranceAndResolutionAreRead) {
  const ResultDocument result = parse_result_document(
      R"({"protocol": 1, "agent": {"name": "a", "version": "1"},
          "metrics": {"gain": {"value": 1.25, "tolerance": 0.001},
                      "y": {"x_name": "alpha", "x": [1, 2], "y": [1, 2],
                            "resolution": {"x": 0.05}},
                      "extra": {"value": null, "tolerance": 0}}})",
      kScalarMetrics);
  EXPECT_EQ(std::get<double>(result.metrics.values.at("gain")), 1.25);
  EXPECT_EQ(result.metrics.resolution.at("gain").value, 0.001);
  EXPECT_EQ(result.metrics.resolution.at("y").x, 0.05);
  EXPECT_EQ(result.metrics.resolution.at("y").value, 0.0);
  EXPECT_EQ(result.metrics.values.count("extra"), 0u);
  EXPECT_EQ(result.metrics.json.at("gain").at("tolerance"), 0.001);  // kept as reported
  // A null value with a tolerance is undefined, as a bare null is.
  const ResultDocument undefined = parse_result_document(
      R"({"protocol": 1, "agent": {"name": "a", "version": "1"},
          "metrics": {"gain": {"value": null, "tolerance": 0.1}}})",
      kScalarMetrics);
  EXPECT_TRUE(std::isnan(std::get<double>(undefined.metrics.values.at("gain"))));

  const std::string head = R"({"protocol": 1, "agent": {"name": "a", "version": "1"}, "metrics": )";
  EXPECT_EQ(error_of(head + R"({"gain": {"value": 1, "tolerance": -1}}})", kScalarMetrics),
            "agent stdout: $.metrics.gain.tolerance: expected a finite number >= 0, found -1");
  EXPECT_EQ(error_of(head + R"({"gain": {"value": 1}}})", kScalarMetrics),
            "agent stdout: $.metrics.gain: expected the key \"tolerance\", found no such key");
  EXPECT_EQ(
      error_of(head + R"({"gain": {"value": 1, "tolerance": 1, "unit": "m"}}})", kScalarMetrics),
      "agent stdout: $.metrics.gain.unit: expected one of the keys value, tolerance, found "
      "an unknown key \"unit\"");
  EXPECT_EQ(error_of(head + R"({"y": {"value": 1, "tolerance": 1}}})", kScalarMetrics),
            "agent stdout: $.metrics.y: expected a series {x_name, x, y} (the claim declares y a "
            "series), found a scalar {value, tolerance}");
  EXPECT_EQ(error_of(head + R"({"y": {"x_name": "a", "x": [1], "y": [1],
                                      "resolution": {"x": "fine"}}}})"),
            "agent stdout: $.metrics.y.resolution.x: expected a finite number >= 0, found a "
            "string");
  EXPECT_EQ(error_of(head + R"({"y": {"x_name": "a", "x": [1], "y": [1],
                                      "resolution": {"z": 1}}}})"),
            "agent stdout: $.metrics.y.resolution.z: expected one of the keys x, y, found an "
            "unknown key \"z\"");
}

}  // namespace
}  // namespace proofline::orchestrator
