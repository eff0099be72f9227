#include "src/report/report_figures.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace proofline::report {
namespace {

using nlohmann::json;

struct Curve {
  std::string metric;
  std::string label;  // the job or variant: "rebuilds[0] rebuild-linear"
  std::string agent;  // the agent alone, for figures with several metrics
  SeriesView series;
  std::string place;             // "rebuilds[0]"; empty for a variant
  bool rebuild = false;          // a rebuild's own curve (comparable with the others)
  json params = json::object();  // the job's params, for the legend
};

// The curves of one figure and what the figure is.
struct Group {
  const PlotSpec* spec = nullptr;  // nullptr: a generic single-metric figure
  std::string title_suffix;        // " (skeptics[0] variants)", " (mass_law = cubic)"
  bool variants = false;
  std::string only_metric;  // a declared plot's variants: one figure per metric
  std::vector<Curve> curves;
};

std::string param_text(const json& params, const std::string& name) {
  if (!params.is_object() || !params.contains(name)) return "(none)";
  const json& value = params[name];
  return value.is_string() ? value.get<std::string>() : value.dump();
}

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : separator) + item;
  return text;
}

// The params whose values differ between the curves of `group` (by name).
std::vector<std::string> differing_params(const Group& group) {
  std::set<std::string> names;
  for (const Curve& curve : group.curves) {
    if (!curve.params.is_object()) continue;
    for (const auto& [name, value] : curve.params.items()) names.insert(name);
  }
  std::vector<std::string> differing;
  for (const std::string& name : names) {
    const std::string first = param_text(group.curves.front().params, name);
    for (const Curve& curve : group.curves) {
      if (param_text(curve.params, name) != first) {
        differing.push_back(name);
        break;
      }
    }
  }
  return differing;
}

// A job's legend names what differs between the curves: its place, its agent only
// when the agents differ, and the params that differ ("rebuilds[1] (mass_law = cubic)").
std::string legend_label(const Curve& curve, const Group& group,
                         const std::vector<std::string>& differing) {
  if (curve.place.empty()) return curve.label;  // a variant: its own label
  bool one_agent = true;
  for (const Curve& other : group.curves) one_agent = one_agent && other.agent == curve.agent;
  std::string label = one_agent ? curve.place : curve.label;
  std::string params;
  for (const std::string& name : differing)
    params += (params.empty() ? "" : ", ") + name + " = " + param_text(curve.params, name);
  return params.empty() ? label : label + " (" + params + ")";
}

plot::Figure figure_of(const std::string& claim_id, const Group& group) {
  const PlotSpec* spec = group.spec;
  std::vector<std::string> metrics;  // in the declared order, else by name
  if (!group.only_metric.empty()) {
    metrics = {group.only_metric};
  } else if (spec) {
    metrics = spec->metrics;
  } else {
    metrics = {group.curves.front().metric};
  }
  std::vector<std::string> present;
  for (const std::string& metric : metrics) {
    for (const Curve& curve : group.curves) {
      if (curve.metric == metric) {
        present.push_back(metric);
        break;
      }
    }
  }
  const bool single_metric = present.size() == 1;

  plot::Figure figure;
  figure.title = claim_id + ": " +
                 (spec && !spec->title.empty() ? spec->title : joined(present, ", ")) +
                 group.title_suffix;
  if (!single_metric) figure.width = 960;  // room for "agent: metric" in the legend

  // x: the declared label, else what the agents called x (all of the names when
  // they differ), never a unit nobody declared.
  std::vector<std::string> x_names;
  for (const Curve& curve : group.curves) {
    const std::string name = curve.series.x_name.empty() ? "x" : curve.series.x_name;
    if (std::find(x_names.begin(), x_names.end(), name) == x_names.end()) x_names.push_back(name);
  }
  figure.x_axis = {spec && !spec->x.label.empty() ? spec->x.label : joined(x_names, " / "),
                   spec ? spec->x.unit : ""};
  if (spec && spec->x.log) figure.x_axis.log_scale = *spec->x.log;
  figure.y_axis = {spec && !spec->y.label.empty() ? spec->y.label : joined(present, ", "),
                   spec ? spec->y.unit : ""};

  std::map<std::string, int> legend_uses;
  const std::vector<std::string> differing = differing_params(group);
  double lowest = INFINITY, highest = 0.0;
  bool all_positive = true;
  for (const std::string& metric : present) {
    for (const Curve& curve : group.curves) {
      if (curve.metric != metric) continue;
      for (double y : curve.series.y) {
        if (!std::isfinite(y)) continue;
        if (y <= 0) all_positive = false;
        lowest = std::min(lowest, y);
        highest = std::max(highest, y);
      }
      std::string metric_name = metric;
      if (spec && spec->legend.count(metric)) metric_name = spec->legend.at(metric);
      std::string label =
          single_metric ? legend_label(curve, group, differing) : curve.agent + ": " + metric_name;
      const int use = ++legend_uses[label];  // a legend never shows one label twice
      if (use > 1) label += " (" + std::to_string(use) + ")";
      figure.series.emplace_back(label, curve.series.x, curve.series.y);
    }
  }
  const bool spans = all_positive && std::isfinite(lowest) && highest > 20 * lowest;
  figure.y_axis.log_scale = spec && spec->y.log ? *spec->y.log && all_positive : spans;

  // The spread band covers comparable series only: a group's variants, or its
  // rebuilds (each computes the same thing); never a skeptic run with other params.
  std::vector<const Curve*> comparable;
  for (const Curve& curve : group.curves) {
    if (group.variants || curve.rebuild) comparable.push_back(&curve);
  }
  if (single_metric && comparable.size() >= 2) {
    const std::vector<double>& x = comparable.front()->series.x;
    bool same_x = true;
    for (const Curve* curve : comparable) same_x = same_x && curve->series.x == x;
    if (same_x) {
      std::vector<double> low(x.size(), INFINITY), high(x.size(), -INFINITY);
      for (const Curve* pointer : comparable) {
        const Curve& curve = *pointer;
        for (std::size_t i = 0; i < x.size(); ++i) {
          if (!std::isfinite(curve.series.y[i])) continue;
          low[i] = std::min(low[i], curve.series.y[i]);
          high[i] = std::max(high[i], curve.series.y[i]);
        }
      }
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (!std::isfinite(low[i])) low[i] = high[i] = std::nan("");
      }
      figure.bands.emplace_back(
          group.variants ? "spread across variants" : "spread across rebuilds", x, low, high);
    }
  }
  return figure;
}

}  // namespace

std::optional<SeriesView> series_of(const json& metric) {
  if (!metric.is_object() || !metric.contains("x") || !metric.contains("y")) return std::nullopt;
  const json& x = metric["x"];
  const json& y = metric["y"];
  if (!x.is_array() || !y.is_array() || x.size() != y.size()) return std::nullopt;
  SeriesView view;
  if (metric.contains("x_name") && metric["x_name"].is_string()) {
    view.x_name = metric["x_name"].get<std::string>();
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    view.x.push_back(x[i].is_number() ? x[i].get<double>() : std::nan(""));
    view.y.push_back(y[i].is_number() ? y[i].get<double>() : std::nan(""));
  }
  return view;
}

std::string job_label(const JobStatus& job) {
  return (job.role == claims::Role::kRebuild ? "rebuilds[" : "skeptics[") +
         std::to_string(job.roster_index) + "] " + job.agent;
}

std::string file_safe(const std::string& text) {
  std::string safe;
  for (char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_';
    safe += keep ? c : '_';
  }
  return safe;
}

std::vector<NamedFigure> figures_for(const ClaimStatus& status, const ReportSection& section,
                                     const rules::MetricDeclarations& declared) {
  std::map<std::string, Group> groups;    // file-name part -> its figure's curves
  std::map<std::string, int> label_uses;  // a job's label never repeats for one metric
  auto add_curves = [&](const json& metrics, const json& params, const std::string& label,
                        const std::string& agent, const std::string& variants_of,
                        const std::string& place, bool rebuild) {
    if (!metrics.is_object()) return;
    for (const auto& [name, value] : metrics.items()) {
      if (!declared.empty() && !declared.count(name)) continue;
      std::optional<SeriesView> series = series_of(value);
      if (!series || series->x.empty()) continue;
      const int use = ++label_uses[label + "\n" + name];
      const std::string unique = use == 1 ? label : label + " (" + std::to_string(use) + ")";
      const PlotSpec* spec = section.plot_of(name);
      std::string key = spec ? joined(spec->metrics, "-") : name;
      // A declared x label is put only on the x it names; another x gets its own figure.
      if (spec && !spec->x.param.empty() && series->x_name != spec->x.param) {
        spec = nullptr;
        key = name + "--over_" + series->x_name;
      }
      std::string suffix;
      if (spec && !spec->group_by.empty()) {
        const std::string value_text = param_text(params, spec->group_by);
        key += "--" + spec->group_by + "=" + value_text;
        suffix += " (" + spec->group_by + " = " + value_text + ")";
      }
      std::string only_metric;
      if (!variants_of.empty()) {
        // Variants are many: with several metrics, one figure per metric, so that a
        // legend names variants only and stays within the palette.
        if (spec && spec->metrics.size() > 1) {
          only_metric = name;
          key += "--" + name;
          suffix += ", " + (spec->legend.count(name) ? spec->legend.at(name) : name);
        }
        key += "--" + variants_of;
        suffix += " (" + variants_of + " variants)";
      }
      Group& group = groups[key];
      group.spec = spec;
      group.title_suffix = suffix;
      group.variants = !variants_of.empty();
      group.only_metric = only_metric;
      group.curves.push_back(Curve{name, unique, agent, *series, place, rebuild,
                                   params.is_object() ? params : json::object()});
    }
  };
  for (const JobStatus& job : status.jobs) {
    if (!job.verdict) continue;
    const claims::VerdictRecord& record = job.verdict->record;
    const std::string owner = (job.role == claims::Role::kRebuild ? "rebuilds[" : "skeptics[") +
                              std::to_string(job.roster_index) + "]";
    add_curves(record.metrics, record.params, job_label(job), job.agent, "", owner,
               job.role == claims::Role::kRebuild);
    for (const claims::VariantRecord& variant : record.variants) {
      json params = record.params.is_object() ? record.params : json::object();
      if (variant.params.is_object()) params.update(variant.params);
      add_curves(variant.metrics, params, variant.label, variant.label, owner, "", false);
    }
  }
  std::vector<NamedFigure> figures;
  for (const auto& [key, group] : groups) {
    figures.push_back(
        {file_safe(status.id) + "--" + file_safe(key) + ".svg", figure_of(status.id, group)});
  }
  return figures;
}

}  // namespace proofline::report
