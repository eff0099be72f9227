#pragma once
// CLAIMS.md: the claims report a researcher reads (docs/design.md §1).
//
// The report is a pure rendering of what the ledger holds: the synthesis'
// statuses, every registered version of every claim and every verdict record.
// It recomputes nothing and judges nothing. Plots are SVG files in a `plots/`
// folder beside CLAIMS.md, linked from it by relative paths. What the report reads
// is gathered by report_input.h; its figures are chosen by report_figures.h.

#include <cstddef>
#include <functional>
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

/// One part of a report, in the same shape: the head (title, counts, summary), one
/// claim's section, or the closing ledger section. A part's Markdown ends with a
/// blank line and no block runs from one part into the next.
using ReportPart = RenderedReport;

struct ReportOptions {
  /// Folder of the plots, relative to CLAIMS.md.
  std::string plots_directory = "plots";
  bool plots = true;
  /// Plots as inline <svg> blocks in the text instead of files (for the HTML view);
  /// RenderedReport::plots is then empty.
  bool inline_plots = false;
  /// Threads rendering claim sections (0: one per core). The output is the same
  /// bytes for any number: sections are rendered apart and written in order.
  int threads = 0;
};

/// Renders the report part by part and calls `emit` with each, in order, on the
/// calling thread; `convert`, when given, is applied to each part first, on the
/// thread that rendered it (the HTML view turns Markdown into HTML there). At most
/// a window of parts is held at once, so memory does not grow with the claims.
void render_report_parts(const ReportInput& input, const ReportOptions& options,
                         const std::function<void(ReportPart&)>& emit,
                         const std::function<void(ReportPart&)>& convert = {});

/// Renders CLAIMS.md and its plots. Claims appear in the order of `statuses`.
RenderedReport render_claims_report(const ReportInput& input, const ReportOptions& options = {});

/// What write_claims_report wrote: plots in the report, and how many of them were
/// (re)written; the others already held exactly their bytes and were left alone.
struct ReportFiles {
  std::size_t plots = 0;
  std::size_t plots_written = 0;
};

/// Renders and writes the report: CLAIMS.md at `path` and its plots, made durable
/// together (report_files.h: one flush at the end, the plots renamed into place
/// before CLAIMS.md), each file whole or as it was. A plot file that already holds
/// its bytes is not rewritten (its modification time stays). Throws InputError or
/// EnvironmentError naming a path that cannot be written.
ReportFiles write_claims_report(const std::string& path, const ReportInput& input,
                                const ReportOptions& options = {});

/// `text` made safe as Markdown inline text and inside a table cell: HTML special
/// characters become entities, Markdown punctuation (`|`, backticks, `*`, `_`,
/// `[`, `]`, `\`, `#`) is backslash-escaped, and line breaks become spaces, so no
/// claim text can open a tag, a code span, a link or a new table row.
std::string markdown_text(const std::string& text);

}  // namespace proofline::report
