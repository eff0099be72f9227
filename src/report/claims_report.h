#pragma once
// CLAIMS.md: the claims report a researcher reads (docs/design.md §1).
//
// The report is a pure rendering of what the ledger holds: the synthesis'
// statuses, every registered version of every claim and every verdict record.
// It recomputes nothing and judges nothing. Plots are SVG files in a `plots/`
// folder beside CLAIMS.md, linked from it by relative paths. What the report reads
// is gathered by report_input.h; its figures are chosen by report_figures.h.

#include <string>
#include <utility>
#include <vector>

#include "src/report/report_input.h"

namespace proofline::report {

/// A rendered report: the Markdown text and each plot as (relative path, SVG text).
struct RenderedReport {
  std::string markdown;
  std::vector<std::pair<std::string, std::string>> plots;
};

struct ReportOptions {
  /// Folder of the plots, relative to CLAIMS.md.
  std::string plots_directory = "plots";
  bool plots = true;
  /// Plots as inline <svg> blocks in the text instead of files (for the HTML view);
  /// RenderedReport::plots is then empty.
  bool inline_plots = false;
};

/// Renders CLAIMS.md and its plots. Claims appear in the order of `statuses`.
RenderedReport render_claims_report(const ReportInput& input, const ReportOptions& options = {});

/// Renders and writes the report: the plots first, then CLAIMS.md at `path`, each
/// file whole or absent (write_file_atomically). Throws InputError naming a path
/// that cannot be written.
void write_claims_report(const std::string& path, const ReportInput& input,
                         const ReportOptions& options = {});

/// `text` made safe as Markdown inline text and inside a table cell: HTML special
/// characters become entities, Markdown punctuation (`|`, backticks, `*`, `_`,
/// `[`, `]`, `\`, `#`) is backslash-escaped, and line breaks become spaces, so no
/// claim text can open a tag, a code span, a link or a new table row.
std::string markdown_text(const std::string& text);

}  // namespace proofline::report
