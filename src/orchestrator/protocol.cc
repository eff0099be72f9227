#include "src/orchestrator/protocol.h"

#include <cctype>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <set>

#include "src/common/input_error.h"
#include "src/common/json_file.h"

namespace proofline::orchestrator {
namespace {

using nlohmann::json;

constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

// JSON paths as the messages print them: $.metrics.y.x, $.variants[2].label.
std::string member(const std::string& path, const std::string& key) { return path + "." + key; }
std::string element(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

std::string non_finite_text(double number) {
  if (std::isnan(number)) return "NaN";
  return number > 0 ? "infinity" : "-infinity";
}

class Validator {
 public:
  Validator(std::string origin, const rules::MetricDeclarations& declared)
      : origin_(std::move(origin)), declared_(declared) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw ProtocolError(origin_ + ": " + path + ": " + message);
  }
  [[noreturn]] void expected(const std::string& path, const std::string& what,
                             const json& found) const {
    fail(path, "expected " + what + ", found " + json_type_phrase(found));
  }

  // Every key of `object` must be one of `allowed`.
  void only_keys(const json& object, const std::string& path,
                 std::initializer_list<const char*> allowed) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool known = false;
      for (const char* key : allowed) known = known || it.key() == key;
      if (known) continue;
      std::string list;
      for (const char* key : allowed) list += (list.empty() ? "" : ", ") + std::string(key);
      fail(member(path, it.key()), "unknown key (protocol v1 allows " + list + ")");
    }
  }

  const json& require(const json& object, const std::string& path, const char* key) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(member(path, key), "missing (required by protocol v1)");
    return *it;
  }

  std::string string_at(const json& value, const std::string& path) const {
    if (!value.is_string()) expected(path, "a string", value);
    return value.get<std::string>();
  }

  // A number, or null for "undefined"; infinities cannot come from JSON text but
  // can from a parsed document, and have no place in the ledger either.
  double number_or_null(const json& value, const std::string& path, const char* what) const {
    if (value.is_null()) return kUndefined;
    if (!value.is_number()) expected(path, what, value);
    const double number = value.get<double>();
    if (!std::isfinite(number))
      fail(path, "expected a finite number, found " + non_finite_text(number));
    return number;
  }

  rules::Series series_at(const json& value, const std::string& path) const {
    only_keys(value, path, {"x_name", "x", "y"});
    rules::Series series;
    series.x_name = string_at(require(value, path, "x_name"), member(path, "x_name"));
    const json& x = require(value, path, "x");
    const json& y = require(value, path, "y");
    if (!x.is_array()) expected(member(path, "x"), "an array of numbers", x);
    if (!y.is_array()) expected(member(path, "y"), "an array of numbers or nulls", y);
    if (x.size() != y.size())
      fail(path, "expected x and y of the same length, found " + std::to_string(x.size()) +
                     " x values and " + std::to_string(y.size()) + " y values");
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::string at = element(member(path, "x"), i);
      if (x[i].is_null())
        fail(at, "expected a number, found null (an x value cannot be undefined)");
      series.x.push_back(number_or_null(x[i], at, "a number"));
    }
    for (std::size_t i = 0; i < y.size(); ++i)
      series.y.push_back(number_or_null(y[i], element(member(path, "y"), i), "a number or null"));
    return series;
  }

  ReportedMetrics metrics_at(const json& value, const std::string& path) const {
    if (!value.is_object()) expected(path, "an object of metrics", value);
    ReportedMetrics metrics;
    metrics.json = value;
    for (auto it = value.begin(); it != value.end(); ++it) {
      const std::string at = member(path, it.key());
      const json& reported = it.value();
      const auto declaration = declared_.find(it.key());
      if (declaration == declared_.end()) {
        // Undeclared: validated for shape, kept in the record, invisible to the rule.
        if (reported.is_object())
          series_at(reported, at);
        else
          number_or_null(reported, at, "a number, null or a series {x_name, x, y}");
        continue;
      }
      if (declaration->second == rules::MetricKind::kScalar) {
        if (reported.is_object())
          fail(at, "expected a number or null (the claim declares " + it.key() +
                       " a scalar), found a series");
        metrics.values.emplace(it.key(), number_or_null(reported, at, "a number or null"));
      } else {
        if (reported.is_null()) continue;  // undefined as a whole: the rule finds it missing
        if (!reported.is_object())
          fail(at, "expected a series {x_name, x, y} or null (the claim declares " + it.key() +
                       " a series), found " + json_type_phrase(reported));
        metrics.values.emplace(it.key(), series_at(reported, at));
      }
    }
    for (const auto& [name, kind] : declared_)
      if (!value.contains(name)) metrics.missing.push_back(name);
    return metrics;
  }

  std::vector<ReportedVariant> variants_at(const json& value, const std::string& path) const {
    if (!value.is_array()) expected(path, "an array of variants", value);
    std::vector<ReportedVariant> variants;
    std::set<std::string> labels;
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string at = element(path, i);
      const json& item = value[i];
      if (!item.is_object()) expected(at, "an object {label, params, metrics}", item);
      only_keys(item, at, {"label", "params", "metrics"});
      ReportedVariant variant;
      variant.label = string_at(require(item, at, "label"), member(at, "label"));
      if (!labels.insert(variant.label).second)
        fail(member(at, "label"), "duplicate variant label \"" + variant.label + "\"");
      if (const auto params = item.find("params"); params != item.end()) {
        if (!params->is_object()) expected(member(at, "params"), "an object", *params);
        variant.params = *params;
      }
      variant.metrics = metrics_at(require(item, at, "metrics"), member(at, "metrics"));
      variants.push_back(std::move(variant));
    }
    return variants;
  }

  std::vector<claims::CheckRecord> checks_at(const json& value, const std::string& path) const {
    if (!value.is_array()) expected(path, "an array of checks", value);
    std::vector<claims::CheckRecord> checks;
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string at = element(path, i);
      const json& item = value[i];
      if (!item.is_object()) expected(at, "an object {name, passed, detail}", item);
      only_keys(item, at, {"name", "passed", "detail"});
      claims::CheckRecord check;
      check.name = string_at(require(item, at, "name"), member(at, "name"));
      const json& passed = require(item, at, "passed");
      if (!passed.is_boolean()) expected(member(at, "passed"), "true or false", passed);
      check.passed = passed.get<bool>();
      if (const auto detail = item.find("detail"); detail != item.end())
        check.detail = string_at(*detail, member(at, "detail"));
      checks.push_back(std::move(check));
    }
    return checks;
  }

  // No NaN or infinity anywhere (params and notes included): the ledger stores
  // canonical JSON, which has no form for them.
  void finite_everywhere(const json& value, const std::string& path) const {
    if (value.is_number_float() && !std::isfinite(value.get<double>()))
      fail(path, "expected a finite number, found " + non_finite_text(value.get<double>()));
    if (value.is_object())
      for (auto it = value.begin(); it != value.end(); ++it)
        finite_everywhere(it.value(), member(path, it.key()));
    if (value.is_array())
      for (std::size_t i = 0; i < value.size(); ++i) finite_everywhere(value[i], element(path, i));
  }

  ResultDocument document(const json& root) const {
    const std::string path = "$";
    if (!root.is_object()) expected(path, "a result document (a JSON object)", root);
    finite_everywhere(root, path);
    ResultDocument result;

    // The version first: a newer document is refused as such, not for its keys.
    const json& protocol = require(root, path, "protocol");
    if (!protocol.is_number_integer())
      expected(member(path, "protocol"), "the integer protocol version", protocol);
    const long long version = protocol.get<long long>();
    if (version > claims::kProtocolVersion)
      fail(member(path, "protocol"), "protocol " + std::to_string(version) +
                                         " is newer than this Proofline reads (" +
                                         std::to_string(claims::kProtocolVersion) + ")");
    if (version < 1) fail(member(path, "protocol"), "expected 1, found " + std::to_string(version));
    result.protocol = static_cast<int>(version);

    only_keys(root, path, {"protocol", "agent", "metrics", "variants", "checks", "notes"});
    const std::string agent_path = member(path, "agent");
    const json& agent = require(root, path, "agent");
    if (!agent.is_object()) expected(agent_path, "an object {name, version}", agent);
    only_keys(agent, agent_path, {"name", "version"});
    result.agent_name = string_at(require(agent, agent_path, "name"), member(agent_path, "name"));
    result.agent_version =
        string_at(require(agent, agent_path, "version"), member(agent_path, "version"));

    result.metrics = metrics_at(require(root, path, "metrics"), member(path, "metrics"));
    if (const auto variants = root.find("variants"); variants != root.end())
      result.variants = variants_at(*variants, member(path, "variants"));
    if (const auto checks = root.find("checks"); checks != root.end())
      result.checks = checks_at(*checks, member(path, "checks"));
    if (const auto notes = root.find("notes"); notes != root.end()) result.notes = *notes;
    return result;
  }

 private:
  std::string origin_;
  const rules::MetricDeclarations& declared_;
};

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
  return Validator(origin, declared).document(document);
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
