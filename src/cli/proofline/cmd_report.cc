// proofline report: CLAIMS.md and its plots from the ledger.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "src/claims/claim_registry.h"
#include "src/cli/command_registry.h"
#include "src/cli/proofline/ledger_access.h"
#include "src/cli/proofline/ledger_location.h"
#include "src/ledger/ledger.h"
#include "src/report/claims_report.h"
#include "src/report/diff.h"
#include "src/report/html_report.h"

namespace proofline::cli {
namespace {

// The marker follows the title and the header lines (claims_report.cc), whose only
// long field is the ledger path.
constexpr std::size_t kReportHeadBytes = 64 * 1024;

struct ReportArgs {
  std::string ledger;
  std::string output = "CLAIMS.md";
  bool no_plots = false;
  bool unverified = false;
  std::string key;  // --key VKEY
  bool json = false;
  bool html = false;
  int threads = 0;  // 0: one per core
};

// The ledger size the report already at `path` was written from (its
// "proofline-ledger-size" marker, in the report's first lines), if there is such a
// report; never an error. Only the head of the file is read, however large it is.
std::optional<std::uint64_t> previous_report_size(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  std::string text(kReportHeadBytes, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  const std::string marker = "<!-- proofline-ledger-size: ";
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) return std::nullopt;
  std::uint64_t size = 0;
  std::size_t i = at + marker.size();
  if (i >= text.size() || !std::isdigit(static_cast<unsigned char>(text[i]))) return std::nullopt;
  for (;
       i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) && size < (1ull << 60);
       ++i)
    size = size * 10 + static_cast<std::uint64_t>(text[i] - '0');
  return size;
}

void run_report(ReportArgs args) {
  if (args.html && args.output == "CLAIMS.md") args.output = "CLAIMS.html";
  std::string checkpoint;
  std::unique_ptr<ledger::Ledger> ledger =
      open_verified(ledger_path(args.ledger), args.unverified, &checkpoint, args.key);
  report::ReportOptions report_options;
  report_options.plots = !args.no_plots;
  report_options.threads = args.threads;
  report::ReportInput input =
      report::gather_report_input(*ledger, claims::PlanOptions{}, args.threads);
  input.checkpoint_note = checkpoint;
  input.unverified = args.unverified;
  // What changed since the report this one replaces (diff ledger --from ITS SIZE).
  const std::optional<std::uint64_t> previous = previous_report_size(args.output);
  if (previous && *previous == input.head.size) {
    input.previous_size = previous;  // the same ledger: nothing changed
  } else if (previous && *previous < input.head.size) {
    input.previous_size = previous;
    input.changes =
        report::diff_statuses(report::prefix_of(input.contents, *previous), input.contents);
  }
  report::ReportFiles files;
  if (args.html) {
    report::write_html_report(args.output, input, report_options);
  } else {
    files = report::write_claims_report(args.output, input, report_options);
  }
  if (args.json) {
    nlohmann::json claims = nlohmann::json::array();
    for (const report::ClaimStatus& status : input.statuses) {
      claims.push_back(report::status_json(status));
    }
    std::cout << json_text(nlohmann::json{
                     {"output", args.output},
                     {"plots", !args.no_plots},
                     {"plot_files", files.plots},
                     {"plot_files_written", files.plots_written},
                     {"head", {{"size", input.head.size}, {"root", to_hex(input.head.root)}}},
                     {"claims", claims}})
              << "\n";
    return;
  }
  std::cout << "wrote " << args.output << " (" << count_text(input.statuses.size(), "claim");
  if (files.plots > 0) {
    std::cout << ", " << count_text(files.plots, "plot") << ", " << files.plots_written
              << " of them new or changed";
  }
  std::cout << ", ledger head " << input.head.size << ":" << to_hex(input.head.root) << ")\n";
}

void add_report(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* command =
      app.add_subcommand("report", "Write CLAIMS.md (and plots/ beside it) from the ledger");
  add_ledger_option(*command, &args->ledger);
  add_reader_options(*command, &args->unverified, &args->key);
  command->add_option("-o,--output", args->output,
                      "Report file (default CLAIMS.md, with --html CLAIMS.html)");
  command->add_flag("--html", args->html,
                    "One self-contained HTML file: the same content, plots as inline SVG");
  command->add_flag("--no-plots", args->no_plots, "Do not write the SVG plots");
  command->add_flag("--json", args->json, "Machine-readable summary of what was written");
  command
      ->add_option("-j,--threads", args->threads,
                   "Threads preparing and rendering the claims (default: one per core); the "
                   "output is the same bytes for any number")
      ->check(CLI::Range(1, 256));
  set_run(*command, [args] {
    run_report(*args);
    return 0;
  });
}

const CommandRegistration kRegistration("proofline", 60, add_report);

}  // namespace
}  // namespace proofline::cli
