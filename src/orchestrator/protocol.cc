#include "src/orchestrator/protocol.h"

#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "src/common/error.h"
#include "src/common/json_file.h"
#include "src/common/json_reader.h"

namespace proofline::orchestrator {
namespace {

using nlohmann::json;

constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

std::string non_finite_text(double number) {
  if (std::isnan(number)) return "NaN";
  return number > 0 ? "infinity" : "-infinity";
}

// The keys protocol v1 allows in each object.
const std::vector<std::string> kDocumentKeys = {"protocol", "agent",  "metrics",
                                                "variants", "checks", "notes"};
const std::vector<std::string> kAgentKeys = {"name", "version", "computing_path"};
const std::vector<std::string> kComputingPathKeys = {
    "engine", "sampling", "aggregation", "mass_law", "standoff", "sources", "other"};
const std::vector<std::string> kSeriesKeys = {"x_name", "x", "y", "resolution"};
const std::vector<std::string> kResolutionKeys = {"x", "y"};
const std::vector<std::string> kToleranceKeys = {"value", "tolerance"};
const std::vector<std::string> kVariantKeys = {"label", "params", "metrics"};
const std::vector<std::string> kCheckKeys = {"name", "passed", "detail"};

// The checks are JsonReader's (src/common/json_reader.h), which throws InputError;
// result_from_json turns that into a ProtocolError.
class Validator {
 public:
  explicit Validator(const rules::MetricDeclarations& declared) : declared_(declared) {}

  // A number, or null for "undefined"; infinities cannot come from JSON text but
  // can from a parsed document, and have no place in the ledger either.
  static double number_or_null(const JsonReader& value, const std::string& what) {
    if (value.json().is_null()) return kUndefined;
    if (!value.json().is_number()) value.fail_expected(what);
    const double number = value.json().get<double>();
    if (!std::isfinite(number))
      value.fail("expected a finite number, found " + non_finite_text(number));
    return number;
  }

  // A stated resolution or tolerance: a finite number >= 0.
  static double resolution_at(const JsonReader& value) {
    const double number = number_or_null(value, "a finite number >= 0");
    if (std::isnan(number) || number < 0) {
      value.fail("expected a finite number >= 0, found " + value.json().dump());
    }
    return number;
  }

  static rules::Series series_at(const JsonReader& value, MetricResolution* resolution = nullptr) {
    value.expect_keys(kSeriesKeys);
    if (const auto stated = value.find("resolution")) {
      stated->expect_object("an object {x, y} of resolutions");
      stated->expect_keys(kResolutionKeys);
      MetricResolution r;
      if (const auto x = stated->find("x")) r.x = resolution_at(*x);
      if (const auto y = stated->find("y")) r.value = resolution_at(*y);
      if (resolution) *resolution = r;
    }
    rules::Series series;
    series.x_name = value.require<std::string>("x_name");
    const JsonReader x = value.at("x");
    const JsonReader y = value.at("y");
    x.expect_array("an array of numbers");
    y.expect_array("an array of numbers or nulls");
    if (x.size() != y.size())
      value.fail("expected x and y of the same length, found " + std::to_string(x.size()) +
                 " x values and " + std::to_string(y.size()) + " y values");
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i].json().is_null())
        x[i].fail("expected a number, found null (an x value cannot be undefined)");
      series.x.push_back(number_or_null(x[i], "a number"));
    }
    for (std::size_t i = 0; i < y.size(); ++i)
      series.y.push_back(number_or_null(y[i], "a number or null"));
    return series;
  }

  // A scalar as a number, null, or {"value": number or null, "tolerance": t}.
  static double scalar_at(const JsonReader& value, const std::string& what,
                          MetricResolution* resolution = nullptr) {
    if (!value.json().is_object()) return number_or_null(value, what);
    value.expect_keys(kToleranceKeys);
    const double tolerance = resolution_at(value.at("tolerance"));
    if (resolution) resolution->value = tolerance;
    return number_or_null(value.at("value"), "a number or null");
  }

  static bool is_toleranced_scalar(const JsonReader& value) {
    return value.json().is_object() &&
           (value.json().contains("value") || value.json().contains("tolerance"));
  }

  ReportedMetrics metrics_at(const JsonReader& value) const {
    value.expect_object("an object of metrics");
    ReportedMetrics metrics;
    metrics.json = value.json();
    for (auto it = value.json().begin(); it != value.json().end(); ++it) {
      const JsonReader reported = value.at(it.key());
      const auto declaration = declared_.find(it.key());
      if (declaration == declared_.end()) {
        // Undeclared: validated for shape, kept in the record, invisible to the rule.
        if (is_toleranced_scalar(reported))
          scalar_at(reported, "");
        else if (reported.json().is_object())
          series_at(reported);
        else
          number_or_null(reported, "a number, null, {value, tolerance} or a series {x_name, x, y}");
        continue;
      }
      MetricResolution resolution;
      if (declaration->second == rules::MetricKind::kScalar) {
        if (reported.json().is_object() && !is_toleranced_scalar(reported))
          reported.fail("expected a number, null or {value, tolerance} (the claim declares " +
                        it.key() + " a scalar), found a series");
        metrics.values.emplace(it.key(), scalar_at(reported, "a number or null", &resolution));
      } else {
        if (reported.json().is_null()) continue;  // undefined as a whole: the rule finds it missing
        reported.expect_object("a series {x_name, x, y} or null (the claim declares " + it.key() +
                               " a series)");
        if (is_toleranced_scalar(reported))
          reported.fail("expected a series {x_name, x, y} (the claim declares " + it.key() +
                        " a series), found a scalar {value, tolerance}");
        metrics.values.emplace(it.key(), series_at(reported, &resolution));
      }
      if (resolution.value > 0 || resolution.x > 0) metrics.resolution[it.key()] = resolution;
    }
    for (const auto& [name, kind] : declared_)
      if (!value.has(name)) metrics.missing.push_back(name);
    return metrics;
  }

  // {"engine", "sampling", "aggregation", "mass_law", "standoff": non-empty strings,
  //  "sources": [non-empty strings], "other": {name: non-empty string}}, each optional.
  static json computing_path_at(const JsonReader& value) {
    value.expect_object(
        "an object {engine, sampling, aggregation, mass_law, standoff, sources, "
        "other}");
    value.expect_keys(kComputingPathKeys);
    auto text = [](const JsonReader& at) {
      if (at.get<std::string>().empty()) at.fail("expected a non-empty string, found \"\"");
    };
    for (const auto& item : value.json().items()) {
      const JsonReader at = value.at(item.key());
      if (item.key() == "sources") {
        at.expect_array("an array of source file paths");
        for (std::size_t i = 0; i < at.size(); ++i) text(at[i]);
      } else if (item.key() == "other") {
        at.expect_object("an object of named computing choices {name: string}");
        for (const auto& other : at.json().items()) text(at.at(other.key()));
      } else {
        text(at);
      }
    }
    return value.json();
  }

  std::vector<ReportedVariant> variants_at(const JsonReader& value) const {
    value.expect_array("an array of variants");
    std::vector<ReportedVariant> variants;
    std::set<std::string> labels;
    for (std::size_t i = 0; i < value.size(); ++i) {
      const JsonReader item = value[i];
      item.expect_object("an object {label, params, metrics}");
      item.expect_keys(kVariantKeys);
      ReportedVariant variant;
      variant.label = item.require<std::string>("label");
      if (!labels.insert(variant.label).second)
        item.at("label").fail("duplicate variant label \"" + variant.label + "\"");
      if (const auto params = item.find("params")) variant.params = params->expect_object().json();
      variant.metrics = metrics_at(item.at("metrics"));
      variants.push_back(std::move(variant));
    }
    return variants;
  }

  static std::vector<claims::CheckRecord> checks_at(const JsonReader& value) {
    value.expect_array("an array of checks");
    std::vector<claims::CheckRecord> checks;
    for (std::size_t i = 0; i < value.size(); ++i) {
      const JsonReader item = value[i];
      item.expect_object("an object {name, passed, detail}");
      item.expect_keys(kCheckKeys);
      claims::CheckRecord check;
      check.name = item.require<std::string>("name");
      check.passed = item.require<bool>("passed");
      if (const auto detail = item.optional<std::string>("detail")) check.detail = *detail;
      checks.push_back(std::move(check));
    }
    return checks;
  }

  // No NaN or infinity anywhere (params and notes included): the ledger stores
  // canonical JSON, which has no form for them.
  static void finite_everywhere(const JsonReader& value) {
    const json& v = value.json();
    if (v.is_number_float() && !std::isfinite(v.get<double>()))
      value.fail("expected a finite number, found " + non_finite_text(v.get<double>()));
    if (v.is_object())
      for (auto it = v.begin(); it != v.end(); ++it) finite_everywhere(value.at(it.key()));
    if (v.is_array())
      for (std::size_t i = 0; i < v.size(); ++i) finite_everywhere(value[i]);
  }

  ResultDocument document(const JsonReader& root) const {
    root.expect_object("a result document (a JSON object)");
    finite_everywhere(root);
    ResultDocument result;

    // The version first: a newer document is refused as such, not for its keys.
    const JsonReader protocol = root.at("protocol");
    const long long version = protocol.get<std::int64_t>("the integer protocol version");
    if (version > claims::kProtocolVersion)
      protocol.fail("protocol " + std::to_string(version) +
                    " is newer than this Proofline reads (" +
                    std::to_string(claims::kProtocolVersion) + ")");
    if (version < 1) protocol.fail("expected 1, found " + std::to_string(version));
    result.protocol = static_cast<int>(version);

    root.expect_keys(kDocumentKeys);
    const JsonReader agent = root.at("agent");
    agent.expect_object("an object {name, version}");
    agent.expect_keys(kAgentKeys);
    result.agent_name = agent.require<std::string>("name");
    result.agent_version = agent.require<std::string>("version");
    if (const auto path = agent.find("computing_path")) {
      result.computing_path = computing_path_at(*path);
    }

    result.metrics = metrics_at(root.at("metrics"));
    if (const auto variants = root.find("variants")) result.variants = variants_at(*variants);
    if (const auto checks = root.find("checks")) result.checks = checks_at(*checks);
    if (const auto notes = root.find("notes")) result.notes = notes->json();
    return result;
  }

 private:
  const rules::MetricDeclarations& declared_;
};

}  // namespace

namespace {

bool blank(std::string_view text) {
  for (char c : text)
    if (c != ' ' && c != '\n' && c != '\r' && c != '\t') return false;
  return true;
}

// A bare NaN or Infinity token (as Python's json.dumps writes them), outside a word.
bool has_non_finite_token(std::string_view text) {
  auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (const std::string_view token : {"NaN", "nan", "Infinity", "inf"}) {
    for (std::size_t at = text.find(token); at != std::string_view::npos;
         at = text.find(token, at + 1)) {
      const bool starts = at == 0 || (!word(text[at - 1]) && text[at - 1] != '"');
      const std::size_t end = at + token.size();
      const bool ends = end == text.size() || (!word(text[end]) && text[end] != '"');
      if (starts && ends) return true;
    }
  }
  return false;
}

// What a person should change, for the two mistakes agents make most.
std::string fix_for(std::string_view text, const std::string& message) {
  if (has_non_finite_token(text))
    return "; use null for an undefined number (JSON has no NaN or infinity)";
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  // Text before the document, or after it ("expected end of input"): log lines.
  if ((first != std::string_view::npos && text[first] != '{') ||
      message.find("expected end of input") != std::string::npos)
    return "; stdout must hold only the result document; write logs to stderr";
  return "";
}

}  // namespace

ResultDocument result_from_json(const json& document, const rules::MetricDeclarations& declared,
                                const std::string& origin) {
  try {
    return Validator(declared).document(JsonReader(document, origin));
  } catch (const InputError& error) {
    throw ProtocolError(error.what());
  }
}

ResultDocument parse_result_document(std::string_view text,
                                     const rules::MetricDeclarations& declared,
                                     const std::string& origin) {
  if (blank(text)) throw ProtocolError(origin + ": empty (expected one JSON result document)");
  json document;
  try {
    document = parse_json_text(text, origin);
  } catch (const InputError& error) {
    const std::string message = error.what();
    throw ProtocolError(message + fix_for(text, message));
  }
  return result_from_json(document, declared, origin);
}

}  // namespace proofline::orchestrator
