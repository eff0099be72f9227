#include "src/claims/report_section.h"

#include <algorithm>
#include <optional>

#include "src/common/error.h"

namespace proofline::report {
namespace {

using nlohmann::json;

// Reads one section, naming every problem by its JSON path (src/common/json_reader.h).
class SectionReader {
 public:
  explicit SectionReader(const rules::MetricDeclarations& metrics) : metrics_(metrics) {}

  ReportSection read(const JsonReader& section) {
    section.expect_object().expect_keys({"plots"});
    ReportSection result;
    const std::optional<JsonReader> plots = section.find("plots");
    if (!plots) return result;
    plots->expect_array("an array of plot declarations");
    for (std::size_t i = 0; i < plots->size(); ++i) result.plots.push_back(read_plot((*plots)[i]));
    return result;
  }

 private:
  static std::string text_at(const JsonReader& object, const std::string& key) {
    return object.optional<std::string>(key).value_or("");
  }
  std::string series_at(const JsonReader& value) const {
    const std::string name = value.get<std::string>("a declared series metric name");
    const auto it = metrics_.find(name);
    if (it == metrics_.end() || it->second != rules::MetricKind::kSeries) {
      value.fail("expected a declared series metric, found " + json(name).dump());
    }
    return name;
  }

  PlotSpec read_plot(const JsonReader& plot) {
    plot.expect_object().expect_keys({"metrics", "title", "x", "y", "legend", "group_by"});
    PlotSpec spec;
    const JsonReader names = plot.at("metrics");
    if (!names.json().is_array() || names.json().empty()) {
      names.fail_expected("a non-empty array of series metric names");
    }
    for (std::size_t k = 0; k < names.size(); ++k) {
      const JsonReader name_at = names[k];
      const std::string name = series_at(name_at);
      if (!placed_.emplace(name, name_at.path().text()).second) {
        name_at.fail("expected each metric in one plot, found " + json(name).dump() +
                     " already at " + placed_[name]);
      }
      spec.metrics.push_back(name);
    }
    spec.title = text_at(plot, "title");
    spec.group_by = text_at(plot, "group_by");
    if (plot.has("group_by") && spec.group_by.empty()) {
      plot.at("group_by").fail("expected a param name, found \"\"");
    }
    spec.x = read_axis(plot, "x");
    spec.y = read_axis(plot, "y");
    if (const std::optional<JsonReader> legend = plot.find("legend")) {
      legend->expect_object();
      for (const auto& item : legend->json().items()) {
        const JsonReader label = legend->at(item.key());
        if (std::find(spec.metrics.begin(), spec.metrics.end(), item.key()) == spec.metrics.end()) {
          label.fail("expected one of this plot's metrics, found " + json(item.key()).dump());
        }
        const std::string text = label.get<std::string>("a non-empty string");
        if (text.empty()) label.fail_expected("a non-empty string");
        spec.legend[item.key()] = text;
      }
    }
    return spec;
  }

  static AxisSpec read_axis(const JsonReader& plot, const std::string& key) {
    AxisSpec axis;
    const std::optional<JsonReader> value = plot.find(key);
    if (!value) return axis;
    value->expect_object();
    if (key == "x") {
      value->expect_keys({"param", "label", "unit", "log"});
    } else {
      value->expect_keys({"label", "unit", "log"});
    }
    axis.param = text_at(*value, "param");
    axis.label = text_at(*value, "label");
    axis.unit = text_at(*value, "unit");
    axis.log = value->optional<bool>("log").value_or(false);
    return axis;
  }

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

ReportSection read_report_section(const JsonReader& section,
                                  const rules::MetricDeclarations& metrics) {
  return SectionReader(metrics).read(section);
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

ReportSection report_section_of(const json& document, const std::string& origin) {
  if (!document.is_object() || !document.contains("report")) return {};
  return read_report_section(JsonReader(document["report"], origin, JsonPath().key("report")),
                             metrics_of(document));
}

}  // namespace proofline::report
