#pragma once
// The optional "report" section of a claim document: how CLAIMS.md presents the
// claim's series (which metrics share a figure, axis labels, units, log scales,
// one figure per value of a param). It is part of the claim document, so it is
// frozen and hashed with the claim, but nothing in it reaches the decision rule:
// changing it changes the pictures, never a verdict.
//
//   "report": {
//     "plots": [
//       {"metrics": ["sigma_arm", "sigma_gamma"],
//        "title": "σ_min along the fixed-bend leg",
//        "x": {"param": "alpha", "label": "arm length scale α", "unit": "1"},
//        "y": {"label": "σ_min", "unit": "m/s per rad/s", "log": true},
//        "legend": {"sigma_arm": "σ_min(J)", "sigma_gamma": "σ_min(Γ)"},
//        "group_by": "mass_law"}
//     ]
//   }
//
// A claim without the section (or a series metric no plot names) gets the generic
// figure: one per series metric, x labelled with the agent's `x_name`, y with the
// metric's name, no unit.
//
// This library depends on nothing but JSON and the metric declarations, so the
// claim parser can validate the section at registration (exit 2, one line naming
// the JSON path) without depending on the report.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/common/json_reader.h"
#include "src/rules/rule.h"

namespace proofline::report {

/// One axis of a declared plot. Empty strings mean "not declared".
struct AxisSpec {
  /// x only: the `x_name` the agents report for this axis (a study param such as
  /// "alpha"). When set, a curve whose x_name differs is not drawn under this
  /// label (it gets a generic figure instead): a label is only ever put on the
  /// quantity it names.
  std::string param;
  std::string label;
  std::string unit;  ///< "1" for a dimensionless quantity; empty: no unit shown
  std::optional<bool> log;
};

struct PlotSpec {
  std::vector<std::string> metrics;  ///< declared series metrics, drawn together
  std::string title;
  AxisSpec x;
  AxisSpec y;
  std::map<std::string, std::string> legend;  ///< metric -> its name in the legend
  /// A job or variant param: one figure per distinct value of it (the figures'
  /// titles say "param = value"); empty: one figure.
  std::string group_by;
};

struct ReportSection {
  std::vector<PlotSpec> plots;

  /// The plot naming `metric`, or nullptr.
  const PlotSpec* plot_of(const std::string& metric) const;
};

/// Reads and checks a "report" section, `section` (a reader naming the claim file
/// and the section's JSON path, "$.report"). Every metric a plot names must be a
/// declared series of `metrics`, and each metric in at most one plot; unknown keys
/// are errors at every level.
/// \throws InputError "ORIGIN: $.report.plots[0].x.unit: expected a string, found a number".
ReportSection read_report_section(const JsonReader& section,
                                  const rules::MetricDeclarations& metrics);

/// The metric declarations of a registered claim document ("metrics"), empty when it
/// has none.
rules::MetricDeclarations metrics_of(const nlohmann::json& document);

/// The section of a registered claim document, read as read_report_section does
/// (the empty section when it has no "report" key).
/// \throws InputError naming `origin` and the JSON path of a malformed section.
ReportSection report_section_of(const nlohmann::json& document, const std::string& origin);

}  // namespace proofline::report
