#include "src/report/explanation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "src/common/error.h"
#include "src/report/synthesis.h"

namespace proofline::report {
namespace {

using nlohmann::json;

std::string pretty_operator(const std::string& op) {
  if (op == ">=") return "≥";
  if (op == "<=") return "≤";
  if (op == "!=") return "≠";
  if (op == "==") return "=";
  return op;
}

bool is_literal(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return end && *end == '\0';
}

std::string side_text(const std::string& source, const std::optional<double>& value) {
  if (is_literal(source)) return source;
  return source + " = " + (value ? plain_number(*value) : std::string("undefined"));
}

double number_or_nan(const json& value) {
  return value.is_number() ? value.get<double>() : std::nan("");
}

}  // namespace

std::optional<rules::Rule> rule_of(const claims::RegisteredClaim& claim,
                                   const claims::RegisteredVersion& version) {
  try {
    return claims::claim_from_registered(claim, version).compiled->rule;
  } catch (const InputError&) {  // the frozen text no longer compiles: no rule to show
    return std::nullopt;
  }
}

rules::MetricSet metric_set_of(const json& metrics) {
  rules::MetricSet set;
  if (!metrics.is_object()) return set;
  for (const auto& [name, value] : metrics.items()) {
    if (value.is_object() && value.contains("x") && value.contains("y") && value["x"].is_array() &&
        value["y"].is_array()) {
      rules::Series series;
      if (value.contains("x_name") && value["x_name"].is_string()) series.x_name = value["x_name"];
      for (const json& x : value["x"]) series.x.push_back(number_or_nan(x));
      for (const json& y : value["y"]) series.y.push_back(number_or_nan(y));
      set[name] = std::move(series);
    } else if (value.is_number() || value.is_null()) {
      set[name] = number_or_nan(value);
    } else if (value.is_object() && value.contains("value")) {  // {value, tolerance}
      set[name] = number_or_nan(value["value"]);
    }
  }
  return set;
}

std::string plain_number(double value) {
  if (!std::isfinite(value)) return "undefined";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  if (std::string(buffer) == "-0") return "0";
  return buffer;
}

std::string signed_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", std::abs(value));
  const std::string magnitude = buffer;
  if (magnitude == "0") return "0";
  return (value < 0 ? "−" : "+") + magnitude;
}

std::string comparison_text(const rules::Comparison& comparison) {
  std::string text = side_text(comparison.left, comparison.left_value) + " " +
                     pretty_operator(comparison.op) + " " +
                     side_text(comparison.right, comparison.right_value);
  if (comparison.margin) {
    text += " (" + signed_number(*comparison.margin) + ")";
  } else if (comparison.holds) {
    text += *comparison.holds ? " (holds)" : " (fails)";
  } else if (!comparison.reason.empty()) {
    text += " (undefined: " + comparison.reason + ")";
  }
  return text;
}

std::vector<std::string> branch_texts(const rules::Rule& rule, const json& metrics) {
  std::map<std::string, std::string> by_branch;
  for (const rules::Comparison& comparison : rule.comparisons(metric_set_of(metrics))) {
    std::string& text = by_branch[comparison.branch];
    text += (text.empty() ? "" : "; ") + comparison_text(comparison);
  }
  std::vector<std::string> texts;
  for (const char* branch : {"confirmed", "broken"}) {
    auto it = by_branch.find(branch);
    if (it != by_branch.end()) texts.push_back(std::string(branch) + ": " + it->second);
  }
  return texts;
}

std::string variants_summary(const claims::VerdictRecord& record) {
  if (record.variants.empty()) return "";
  std::map<std::string, int> counts;
  for (const claims::VariantRecord& variant : record.variants) ++counts[to_string(variant.verdict)];
  std::vector<std::pair<std::string, int>> ordered(counts.begin(), counts.end());
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  const std::string total = std::to_string(record.variants.size());
  std::string text =
      std::to_string(ordered.front().second) + "/" + total + " variants " + ordered.front().first;
  for (std::size_t i = 1; i < ordered.size(); ++i) {
    text += ", " + std::to_string(ordered[i].second) + " " + ordered[i].first;
  }
  return text;
}

std::string needed_reason(const std::string& reason, const std::vector<std::string>& used) {
  const std::string marker = " (not reported: ";
  const std::size_t begin = reason.find(marker);
  if (begin == std::string::npos || reason.back() != ')') return reason;
  const std::string list =
      reason.substr(begin + marker.size(), reason.size() - 1 - begin - marker.size());
  std::string kept;
  std::size_t start = 0;
  while (start <= list.size()) {
    std::size_t comma = list.find(", ", start);
    if (comma == std::string::npos) comma = list.size();
    const std::string name = list.substr(start, comma - start);
    if (std::find(used.begin(), used.end(), name) != used.end()) {
      kept += (kept.empty() ? "" : ", ") + name;
    }
    start = comma + 2;
  }
  const std::string head = reason.substr(0, begin);
  return kept.empty() ? head : head + marker + kept + ")";
}

std::vector<std::string> margin_lines(const claims::RegisteredClaim& claim,
                                      const ClaimStatus& status) {
  const std::optional<rules::Rule> rule = rule_of(claim, claim.latest());
  return margin_lines(rule ? &*rule : nullptr, status);
}

std::vector<std::string> margin_lines(const rules::Rule* rule, const ClaimStatus& status) {
  std::vector<std::string> lines;
  const std::vector<std::string> used = rule ? rule->metrics_used() : std::vector<std::string>{};
  for (const JobStatus& job : status.jobs) {
    if (!job.verdict) continue;
    const claims::VerdictRecord& record = job.verdict->record;
    std::string line = (job.role == claims::Role::kRebuild ? "rebuilds[" : "skeptics[") +
                       std::to_string(job.roster_index) + "] " + job.agent + ": " +
                       claims::to_string(record.verdict);
    if (record.verdict == claims::Verdict::kError) {
      line += " (" + needed_reason(record.reason, used) + ")";
    } else if (job.role == claims::Role::kSkeptic && !record.variants.empty()) {
      line += "; " + variants_summary(record);
    } else if (rule) {
      for (const std::string& text : branch_texts(*rule, record.metrics)) line += "; " + text;
    }
    if (job.role == claims::Role::kSkeptic) line += job.refutes ? "; refutes" : "; does not refute";
    lines.push_back(line);
  }
  return lines;
}

}  // namespace proofline::report
