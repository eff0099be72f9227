#include "agents/common/result.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace proofline::agents {

nlohmann::json number_or_null(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

nlohmann::json series(const std::string& x_name, const std::vector<double>& x,
                      const std::vector<double>& y) {
  if (x.size() != y.size()) {
    throw std::invalid_argument("series " + x_name + ": expected as many y as x values, got " +
                                std::to_string(y.size()) + " and " + std::to_string(x.size()));
  }
  nlohmann::json ys = nlohmann::json::array();
  for (double value : y) ys.push_back(number_or_null(value));
  return {{"x_name", x_name}, {"x", x}, {"y", ys}};
}

nlohmann::json scalar_with_tolerance(double value, double tolerance) {
  return {{"value", number_or_null(value)}, {"tolerance", tolerance}};
}

nlohmann::json ComputingPath::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  const std::pair<const char*, const std::string*> fields[] = {{"engine", &engine},
                                                               {"sampling", &sampling},
                                                               {"aggregation", &aggregation},
                                                               {"mass_law", &mass_law},
                                                               {"standoff", &standoff}};
  for (const auto& [key, value] : fields) {
    if (!value->empty()) out[key] = *value;
  }
  if (!sources.empty()) out["sources"] = sources;
  for (const auto& [key, value] : other) out["other"][key] = value;
  return out;
}

nlohmann::json check(const std::string& name, bool passed, const std::string& detail) {
  return {{"name", name}, {"passed", passed}, {"detail", detail}};
}

nlohmann::json result_document(const AgentInfo& info, const Measurement& measurement) {
  nlohmann::json document = {{"protocol", 1},
                             {"agent", {{"name", info.name}, {"version", info.version}}},
                             {"metrics", measurement.metrics},
                             {"checks", measurement.checks}};
  const nlohmann::json path = measurement.computing_path.to_json();
  if (!path.empty()) document["agent"]["computing_path"] = path;
  if (!measurement.variants.empty()) document["variants"] = measurement.variants;
  if (!measurement.notes.empty()) document["notes"] = measurement.notes;
  return document;
}

std::string short_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace proofline::agents
