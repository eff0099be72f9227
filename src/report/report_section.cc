#include "src/report/report_section.h"

#include <algorithm>
#include <regex>

#include "src/common/input_error.h"
#include "src/common/json_file.h"

namespace proofline::report {
namespace {

using nlohmann::json;

// Reads one section, naming every problem by its JSON path under `origin`.
class SectionReader {
 public:
  SectionReader(std::string origin, const rules::MetricDeclarations& metrics)
      : origin_(std::move(origin)), metrics_(metrics) {}

  ReportSection read(const json& section, const std::string& path) {
    expect_object(section, path);
    check_keys(section, path, {"plots"});
    ReportSection result;
    if (!section.contains("plots")) return result;
    const json& plots = section["plots"];
    const std::string plots_path = path + ".plots";
    if (!plots.is_array()) fail_expected(plots_path, "an array of plot declarations", plots);
    for (std::size_t i = 0; i < plots.size(); ++i) {
      result.plots.push_back(read_plot(plots[i], plots_path + "[" + std::to_string(i) + "]"));
    }
    return result;
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw InputError(origin_ + ": " + path + ": " + message);
  }
  [[noreturn]] void fail_expected(const std::string& path, const std::string& expected,
                                  const json& found) const {
    fail(path, "expected " + expected + ", found " + json_type_phrase(found));
  }
  void expect_object(const json& value, const std::string& path) const {
    if (!value.is_object()) fail_expected(path, "an object", value);
  }
  void check_keys(const json& object, const std::string& path,
                  const std::vector<std::string>& allowed) const {
    for (const auto& item : object.items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) != allowed.end()) continue;
      std::string list;
      for (const std::string& key : allowed) list += (list.empty() ? "" : ", ") + key;
      fail(key_path(path, item.key()), "expected one of the keys " + list +
                                           ", found an unknown key " + json(item.key()).dump());
    }
  }
  static std::string key_path(const std::string& path, const std::string& key) {
    static const std::regex kPlain("[A-Za-z_][A-Za-z0-9_-]*");
    return std::regex_match(key, kPlain) ? path + "." + key : path + "[" + json(key).dump() + "]";
  }
  std::string text_at(const json& object, const std::string& path, const char* key) const {
    if (!object.contains(key)) return "";
    const json& value = object[key];
    if (!value.is_string()) fail_expected(key_path(path, key), "a string", value);
    return value.get<std::string>();
  }
  std::string series_at(const json& value, const std::string& path) const {
    if (!value.is_string()) fail_expected(path, "a declared series metric name", value);
    const std::string name = value.get<std::string>();
    const auto it = metrics_.find(name);
    if (it == metrics_.end() || it->second != rules::MetricKind::kSeries) {
      fail(path, "expected a declared series metric, found " + json(name).dump());
    }
    return name;
  }

  PlotSpec read_plot(const json& plot, const std::string& path) {
    expect_object(plot, path);
    check_keys(plot, path, {"metrics", "title", "x", "y", "legend", "group_by"});
    PlotSpec spec;
    const std::string metrics_path = path + ".metrics";
    if (!plot.contains("metrics")) {
      fail(path, "expected the key \"metrics\", found no such key");
    }
    const json& names = plot["metrics"];
    if (!names.is_array() || names.empty()) {
      fail_expected(metrics_path, "a non-empty array of series metric names", names);
    }
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string at = metrics_path + "[" + std::to_string(k) + "]";
      const std::string name = series_at(names[k], at);
      if (!placed_.emplace(name, at).second) {
        fail(at, "expected each metric in one plot, found " + json(name).dump() + " already at " +
                     placed_[name]);
      }
      spec.metrics.push_back(name);
    }
    spec.title = text_at(plot, path, "title");
    spec.group_by = text_at(plot, path, "group_by");
    if (plot.contains("group_by") && spec.group_by.empty()) {
      fail(path + ".group_by", "expected a param name, found \"\"");
    }
    spec.x = read_axis(plot, path, "x");
    spec.y = read_axis(plot, path, "y");
    if (plot.contains("legend")) {
      const std::string legend_path = path + ".legend";
      expect_object(plot["legend"], legend_path);
      for (const auto& [metric, label] : plot["legend"].items()) {
        const std::string at = key_path(legend_path, metric);
        if (std::find(spec.metrics.begin(), spec.metrics.end(), metric) == spec.metrics.end()) {
          fail(at, "expected one of this plot's metrics, found " + json(metric).dump());
        }
        if (!label.is_string() || label.get<std::string>().empty()) {
          fail_expected(at, "a non-empty string", label);
        }
        spec.legend[metric] = label.get<std::string>();
      }
    }
    return spec;
  }

  AxisSpec read_axis(const json& plot, const std::string& plot_path, const char* key) const {
    AxisSpec axis;
    if (!plot.contains(key)) return axis;
    const std::string path = plot_path + "." + key;
    const json& value = plot[key];
    expect_object(value, path);
    if (key[0] == 'x') {
      check_keys(value, path, {"param", "label", "unit", "log"});
    } else {
      check_keys(value, path, {"label", "unit", "log"});
    }
    axis.param = text_at(value, path, "param");
    axis.label = text_at(value, path, "label");
    axis.unit = text_at(value, path, "unit");
    if (value.contains("log")) {
      if (!value["log"].is_boolean()) fail_expected(path + ".log", "true or false", value["log"]);
      axis.log = value["log"].get<bool>();
    }
    return axis;
  }

  std::string origin_;
  const rules::MetricDeclarations& metrics_;
  std::map<std::string, std::string> placed_;  // metric -> the path of the plot naming it
};

}  // namespace

const PlotSpec* ReportSection::plot_of(const std::string& metric) const {
  for (const PlotSpec& plot : plots) {
    if (std::find(plot.metrics.begin(), plot.metrics.end(), metric) != plot.metrics.end()) {
      return &plot;
    }
  }
  return nullptr;
}

ReportSection read_report_section(const json& section, const std::string& origin,
                                  const std::string& path,
                                  const rules::MetricDeclarations& metrics) {
  return SectionReader(origin, metrics).read(section, path);
}

rules::MetricDeclarations metrics_of(const json& document) {
  rules::MetricDeclarations metrics;
  if (document.is_object() && document.contains("metrics") && document["metrics"].is_object()) {
    for (const auto& [name, kind] : document["metrics"].items()) {
      metrics[name] = kind == "series" ? rules::MetricKind::kSeries : rules::MetricKind::kScalar;
    }
  }
  return metrics;
}

ReportSection report_section_of(const json& document) {
  if (!document.is_object() || !document.contains("report")) return {};
  try {
    return read_report_section(document["report"], "claim", "$.report", metrics_of(document));
  } catch (const InputError&) {
    return {};
  }
}

}  // namespace proofline::report
