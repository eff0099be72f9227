#pragma once
// The figures of CLAIMS.md: which series of which jobs and variants share a plot,
// and how its axes and legend are labelled. The claim's "report" section
// (report_section.h) decides groups, labels and units; without it every series
// metric gets a generic figure of its own, its x labelled with the agents' x_name,
// its y with the metric's name, and no unit: nothing about the domain is assumed.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/claims/report_section.h"
#include "src/plot/svg_plot.h"
#include "src/report/synthesis.h"
#include "src/rules/rule.h"

namespace proofline::report {

/// A series metric as an agent reported it ({x_name, x, y}); null points are NaN.
/// The rules library's Series: the rule and the figure read the same shape.
using SeriesView = rules::Series;

/// `metric` as a series, or nullopt when it is a scalar or malformed.
std::optional<SeriesView> series_of(const nlohmann::json& metric);

/// A job as the report names it: "rebuilds[0] rebuild-linear".
std::string job_label(const JobStatus& job);

/// `text` with every character outside [A-Za-z0-9_-] replaced by '_'.
std::string file_safe(const std::string& text);

struct NamedFigure {
  std::string file;  ///< "CLAIM--GROUP.svg", unique within the claim
  plot::Figure figure;
};

/// The figures of one claim: for each declared plot (or each undeclared series
/// metric) one figure of every job's curves, and one more per skeptic (or rebuild)
/// with variants, so that each figure has few series; with `group_by`, one per value
/// of that param. A single-metric figure measured by several agents on the same x
/// also shows the band between their smallest and largest values. No legend shows
/// one label twice.
/// Only the series `declared` names are drawn (an agent may report more: they stay in
/// the measurement tables); an empty `declared` draws every series.
std::vector<NamedFigure> figures_for(const ClaimStatus& status, const ReportSection& section,
                                     const rules::MetricDeclarations& declared = {});

}  // namespace proofline::report
