#include "src/orchestrator/resolution.h"

#include <functional>
#include <variant>
#include <vector>

#include "src/rules/value.h"

namespace proofline::orchestrator {
namespace {

// One toleranced quantity: a scalar's value, a series' y values or its x values.
struct Quantity {
  std::string metric;
  enum class Part { kScalar, kY, kX } part = Part::kScalar;
  double bound = 0.0;

  std::string name() const {
    switch (part) {
      case Part::kScalar:
        return metric;
      case Part::kY:
        return metric + ".y";
      case Part::kX:
        return metric + ".x";
    }
    return metric;
  }
  const char* what() const {
    return part == Part::kScalar ? "tolerance" : part == Part::kY ? "y resolution" : "x resolution";
  }
};

std::vector<Quantity> quantities_of(const ReportedMetrics& metrics) {
  std::vector<Quantity> quantities;
  for (const auto& [name, resolution] : metrics.resolution) {
    const auto value = metrics.values.find(name);
    if (value == metrics.values.end()) continue;
    if (std::holds_alternative<double>(value->second)) {
      if (resolution.value > 0)
        quantities.push_back({name, Quantity::Part::kScalar, resolution.value});
    } else {
      if (resolution.value > 0) quantities.push_back({name, Quantity::Part::kY, resolution.value});
      if (resolution.x > 0) quantities.push_back({name, Quantity::Part::kX, resolution.x});
    }
  }
  return quantities;
}

// `metrics` with each quantity moved by sign * bound (sign in {-1, 0, +1}).
rules::MetricSet moved(const rules::MetricSet& metrics, const std::vector<Quantity>& quantities,
                       const std::vector<int>& signs) {
  rules::MetricSet result = metrics;
  for (std::size_t i = 0; i < quantities.size(); ++i) {
    if (signs[i] == 0) continue;
    const Quantity& q = quantities[i];
    const double delta = signs[i] * q.bound;
    rules::MetricValue& value = result.at(q.metric);
    if (q.part == Quantity::Part::kScalar) {
      std::get<double>(value) += delta;
    } else {
      rules::Series& series = std::get<rules::Series>(value);
      for (double& v : q.part == Quantity::Part::kX ? series.x : series.y) v += delta;
    }
  }
  return result;
}

std::string describe(const std::vector<Quantity>& quantities, const std::vector<int>& signs) {
  std::string text;
  for (std::size_t i = 0; i < quantities.size(); ++i) {
    if (signs[i] == 0) continue;
    text += (text.empty() ? "" : "; ") + quantities[i].name() + (signs[i] > 0 ? " + " : " − ") +
            rules::format_number(quantities[i].bound) + " (" + quantities[i].what() + ")";
  }
  return text;
}

// The sign combinations tried: all 3^n for n up to the exhaustive limit, else each
// quantity alone either way and all of them together either way.
std::vector<std::vector<int>> combinations(std::size_t n) {
  std::vector<std::vector<int>> out;
  if (n <= static_cast<std::size_t>(kExhaustiveResolutionQuantities)) {
    std::vector<int> signs(n, -1);
    while (true) {
      bool any = false;
      for (int s : signs) any = any || s != 0;
      if (any) out.push_back(signs);
      std::size_t i = 0;
      while (i < n && signs[i] == 1) signs[i++] = -1;
      if (i == n) break;
      ++signs[i];
    }
    return out;
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int sign : {-1, 1}) {
      std::vector<int> signs(n, 0);
      signs[i] = sign;
      out.push_back(signs);
    }
  }
  out.push_back(std::vector<int>(n, -1));
  out.push_back(std::vector<int>(n, 1));
  return out;
}

// The first combination for which `differs` returns an outcome text.
std::optional<ResolutionFlip> search(
    const ReportedMetrics& metrics,
    const std::function<std::optional<std::string>(const rules::MetricSet&)>& differs) {
  const std::vector<Quantity> quantities = quantities_of(metrics);
  if (quantities.empty()) return std::nullopt;
  for (const std::vector<int>& signs : combinations(quantities.size())) {
    if (auto outcome = differs(moved(metrics.values, quantities, signs))) {
      return ResolutionFlip{describe(quantities, signs), *outcome};
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<ResolutionFlip> rule_flip_within_resolution(const rules::Rule& rule,
                                                          const ReportedMetrics& metrics,
                                                          rules::Decision nominal) {
  return search(metrics, [&](const rules::MetricSet& values) -> std::optional<std::string> {
    const rules::RuleVerdict verdict = rule.evaluate(values);
    if (verdict.decision == nominal) return std::nullopt;
    return std::string(rules::to_string(verdict.decision)) + " (" + verdict.reason + ")";
  });
}

std::optional<ResolutionFlip> condition_flip_within_resolution(const rules::Rule& rule,
                                                               const rules::Condition& condition,
                                                               const ReportedMetrics& metrics) {
  return search(metrics, [&](const rules::MetricSet& values) -> std::optional<std::string> {
    const rules::Truth truth = rule.evaluate(condition, values);
    if (truth.value == std::optional<bool>(true)) return std::nullopt;
    return truth.value ? std::string("false") : "undefined (" + truth.reason + ")";
  });
}

}  // namespace proofline::orchestrator
