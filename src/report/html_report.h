#pragma once
// CLAIMS.md as one self-contained HTML file (`proofline report --html`): the same
// Markdown rendered by cmark-gfm (tables extension), every plot as inline SVG, the
// summary's claim links pointing at each claim's anchor, one inline stylesheet and
// no script or remote resource of any kind.

#include <string>

#include "src/report/claims_report.h"

namespace proofline::report {

/// The HTML document for `input`, rendered with ReportOptions::inline_plots.
std::string render_html_report(const ReportInput& input, ReportOptions options = {});

/// Writes it whole or not at all, streamed part by part: what it holds beyond `input`
/// is the summary part (a table row per claim, converted whole) and a window of claim
/// sections. Throws InputError or EnvironmentError naming `path` on failure.
void write_html_report(const std::string& path, const ReportInput& input,
                       ReportOptions options = {});

}  // namespace proofline::report
