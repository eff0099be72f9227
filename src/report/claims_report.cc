#include "report/claims_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "orchestrator/runner.h"
#include "plot/svg_plot.h"

namespace proofline::report {
namespace {

using nlohmann::json;
using orchestrator::RegisteredClaim;
using orchestrator::RegisteredVersion;
using orchestrator::VerdictRecord;

// ---------------------------------------------------------------- formatting

std::string number_text(double value) {
  if (!std::isfinite(value)) return "—";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

std::string json_value_text(const json& value) {
  if (value.is_number()) return number_text(value.get<double>());
  if (value.is_null()) return "—";
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_string()) return markdown_text(value.get<std::string>());
  return markdown_text(value.dump());
}

std::string short_hash(const std::string& hash) { return hash.substr(0, 12); }

std::string code(const std::string& text) {
  // Inline code that cannot be broken out of: the text is escaped like any other
  // and set in <code>, where Markdown punctuation is shown literally.
  return "<code>" + markdown_text(text) + "</code>";
}

std::string lets_text(const json& lets) {
  if (!lets.is_object() || lets.empty()) return "";
  std::string text;
  for (const auto& [name, value] : lets.items()) {
    if (!text.empty()) text += ", ";
    text += markdown_text(name) + " = " + json_value_text(value);
  }
  return text;
}

std::string anchor_of(const std::string& id) { return "claim-" + id; }

// ------------------------------------------------------------------- series

struct SeriesView {
  std::string x_name;
  std::vector<double> x;
  std::vector<double> y;  // NaN where the agent reported null
};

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

// Series metrics that belong in one plot: every "...sigma..." metric with the same
// prefix before "sigma" (the σ_min of J, J⊕ and Γ on one leg), others alone.
std::string plot_group_of(const std::string& metric) {
  const std::size_t sigma = metric.find("sigma");
  return sigma == std::string::npos ? metric : metric.substr(0, sigma) + "sigma";
}

plot::Axis x_axis_for(const std::string& x_name) {
  if (x_name == "alpha") return {"length scale α", "1"};
  if (x_name == "theta3_deg") return {"elbow angle θ3", "deg"};
  return {x_name, ""};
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

const RegisteredClaim* find_claim(const LedgerContents& contents, const std::string& id) {
  for (const RegisteredClaim& claim : contents.claims) {
    if (claim.id == id) return &claim;
  }
  return nullptr;
}

std::string job_label(const JobStatus& job) {
  return (job.role == "rebuild" ? "rebuilds[" : "skeptics[") + std::to_string(job.roster_index) +
         "] " + job.agent;
}

// ------------------------------------------------------------------ plots

struct Curve {
  std::string label;  // the job: "rebuilds[0] rebuild-linear"
  std::string agent;  // the agent alone, for figures with several metrics
  SeriesView series;
};

// One figure per plot group of a claim, with a curve for every job and metric of the
// group; a single-metric group measured by several agents on the same x also gets
// the band between their smallest and largest values.
std::vector<std::pair<std::string, plot::Figure>> figures_for(const ClaimStatus& status) {
  std::map<std::string, std::vector<std::pair<std::string, Curve>>>
      groups;  // group -> (metric, curve)
  for (const JobStatus& job : status.jobs) {
    if (!job.verdict) continue;
    const json& metrics = job.verdict->record.metrics;
    if (!metrics.is_object()) continue;
    for (const auto& [name, value] : metrics.items()) {
      std::optional<SeriesView> series = series_of(value);
      if (!series || series->x.empty()) continue;
      groups[plot_group_of(name)].push_back({name, Curve{job_label(job), job.agent, *series}});
    }
  }
  std::vector<std::pair<std::string, plot::Figure>> figures;
  for (auto& [group, curves] : groups) {
    std::map<std::string, int> metric_count;
    for (const auto& [metric, curve] : curves) ++metric_count[metric];
    const bool single_metric = metric_count.size() == 1;

    std::string metric_names;
    for (const auto& [metric, count] : metric_count) {
      metric_names += (metric_names.empty() ? "" : ", ") + metric;
    }
    plot::Figure figure;
    figure.title = status.id + ": " + metric_names;
    if (!single_metric) figure.width = 960;  // room for "agent: metric" in the legend
    figure.x_axis = x_axis_for(curves.front().second.series.x_name);
    if (single_metric) {
      figure.y_axis = {curves.front().first, ""};
    } else {  // a "...sigma" group: the prefix names the leg ("standoff_", "neutral_")
      std::string leg = group.substr(0, group.rfind("sigma"));
      if (!leg.empty() && leg.back() == '_') leg.pop_back();
      figure.y_axis = {leg.empty() ? "σ_min" : "σ_min, " + leg, ""};
    }
    double lowest = INFINITY, highest = 0.0;
    bool all_positive = true;
    for (const auto& [metric, curve] : curves) {
      for (double y : curve.series.y) {
        if (!std::isfinite(y)) continue;
        if (y <= 0) all_positive = false;
        lowest = std::min(lowest, y);
        highest = std::max(highest, y);
      }
      const std::string label = single_metric ? curve.label : curve.agent + ": " + metric;
      figure.series.emplace_back(label, curve.series.x, curve.series.y);
    }
    figure.y_axis.log_scale = all_positive && std::isfinite(lowest) && highest > 20 * lowest;

    if (single_metric && curves.size() >= 2) {
      const std::vector<double>& x = curves.front().second.series.x;
      bool same_x = true;
      for (const auto& [metric, curve] : curves) same_x = same_x && curve.series.x == x;
      if (same_x) {
        std::vector<double> low(x.size(), INFINITY), high(x.size(), -INFINITY);
        for (const auto& [metric, curve] : curves) {
          for (std::size_t i = 0; i < x.size(); ++i) {
            if (!std::isfinite(curve.series.y[i])) continue;
            low[i] = std::min(low[i], curve.series.y[i]);
            high[i] = std::max(high[i], curve.series.y[i]);
          }
        }
        for (std::size_t i = 0; i < x.size(); ++i) {
          if (!std::isfinite(low[i])) low[i] = high[i] = std::nan("");
        }
        figure.bands.emplace_back("spread across agents", x, low, high);
      }
    }
    figures.emplace_back(file_safe(status.id) + "--" + file_safe(group) + ".svg", figure);
  }
  return figures;
}

// ----------------------------------------------------------------- sections

class Writer {
 public:
  Writer(const ReportInput& input, const ReportOptions& options)
      : input_(input), options_(options) {}

  RenderedReport render() {
    out_ << "# Claims report\n\n";
    out_ << "Generated " << markdown_text(input_.generated_time) << " from the ledger "
         << code(input_.ledger_path) << " (" << input_.head.size << " entries) at project commit "
         << code(input_.project_commit) << ". Every verdict below was computed by Proofline "
         << "from the rule frozen when the claim was registered; the report only renders "
         << "the ledger.\n\n";
    if (input_.unverified) {
      out_ << "**UNVERIFIED**: written with `--unverified`; the ledger's latest signed "
           << "checkpoint was not checked or did not check out.\n\n";
    }
    summary();
    for (const ClaimStatus& status : input_.statuses) claim_section(status);
    ledger_section();
    return RenderedReport{out_.str(), std::move(plots_)};
  }

 private:
  void summary() {
    out_ << "## Summary\n\n";
    out_ << "| claim | status | with ancestors | rebuilds | skeptics refuting | stale | origin |\n";
    out_ << "|---|---|---|---|---|---|---|\n";
    for (const ClaimStatus& status : input_.statuses) {
      const RegisteredClaim* claim = find_claim(input_.contents, status.id);
      std::string origin;
      if (claim && claim->latest().document.contains("origin")) {
        origin = json_value_text(claim->latest().document["origin"]);
      }
      out_ << "| [" << markdown_text(status.id) << "](#" << anchor_of(status.id) << ") | **"
           << status.status << "** | " << (status.ancestors_hold ? "yes" : "no") << " | "
           << markdown_text(status.rebuilds.verdict.empty() ? "—" : status.rebuilds.verdict) << " "
           << status.rebuilds.agree << "/" << status.rebuilds.total << " | "
           << status.skeptics.refuted << "/" << status.skeptics.total << " | "
           << (status.stale ? "yes" : "no") << " | " << origin << " |\n";
    }
    out_ << "\n";
  }

  void claim_section(const ClaimStatus& status) {
    const RegisteredClaim* claim = find_claim(input_.contents, status.id);
    const json document = claim ? claim->latest().document : json::object();
    const std::string title =
        document.contains("title") && document["title"].is_string() ? document["title"] : "";
    out_ << "<a id=\"" << anchor_of(status.id) << "\"></a>\n\n";
    out_ << "## " << markdown_text(status.id) << ": " << markdown_text(title) << "\n\n";
    out_ << "**" << status.status << "** — rebuilds "
         << markdown_text(status.rebuilds.verdict.empty() ? "none" : status.rebuilds.verdict) << " "
         << status.rebuilds.agree << "/" << status.rebuilds.total << ", skeptics refuting "
         << status.skeptics.refuted << "/" << status.skeptics.total << ", version "
         << status.version << (status.stale ? ", **stale**" : "") << ".\n\n";
    for (const std::string& reason : status.reasons) out_ << "- " << markdown_text(reason) << "\n";
    for (const std::string& reason : status.stale_reasons) {
      out_ << "- stale: " << markdown_text(reason) << "\n";
    }
    if (!status.reasons.empty() || !status.stale_reasons.empty()) out_ << "\n";

    if (document.contains("statement")) {
      out_ << "> " << json_value_text(document["statement"]) << "\n\n";
    }
    if (document.contains("origin"))
      out_ << "Origin: " << json_value_text(document["origin"]) << "\n\n";
    if (document.contains("depends_on") && !document["depends_on"].empty()) {
      out_ << "Depends on: ";
      bool first = true;
      for (const json& ancestor : document["depends_on"]) {
        const std::string id = ancestor.is_string() ? ancestor.get<std::string>() : ancestor.dump();
        out_ << (first ? "" : ", ") << "[" << markdown_text(id) << "](#" << anchor_of(file_safe(id))
             << ")";
        first = false;
      }
      out_ << (status.ancestors_hold ? " — every ancestor holds"
                                     : " — **an ancestor does not hold**");
      for (const std::string& id : status.failing_ancestors)
        out_ << "; " << markdown_text(id) << " does not hold";
      for (const std::string& id : status.unknown_ancestors)
        out_ << "; " << markdown_text(id) << " is not registered";
      out_ << ".\n\n";
    }
    if (claim) rule_section(*claim);
    agents_table(status);
    measurement_tables(status);
    variant_tables(status);
    if (options_.plots) plot_section(status);
    provenance_table(status);
  }

  void rule_section(const RegisteredClaim& claim) {
    const RegisteredVersion& latest = claim.latest();
    out_ << "### Rule\n\n";
    out_ << "Version " << latest.version << ", registered " << markdown_text(latest.time)
         << " (ledger entry " << latest.seq << "), claim hash " << code(latest.hash) << ":\n\n";
    // The rule grammar has no backticks, so a fence cannot be closed from inside.
    out_ << "```json\n"
         << (latest.document.contains("rule") ? latest.document["rule"].dump(2) : "{}")
         << "\n```\n\n";
    if (claim.versions.size() > 1) {
      out_ << "Amendments (every version stays in the ledger; verdicts stay tied to the "
              "version they were computed under):\n\n";
      out_ << "| version | registered | hash | reason | previous hash |\n|---|---|---|---|---|\n";
      for (const RegisteredVersion& version : claim.versions) {
        out_ << "| " << version.version << " | " << markdown_text(version.time) << " | "
             << code(short_hash(version.hash)) << " | " << markdown_text(version.reason) << " | "
             << code(short_hash(version.previous_hash)) << " |\n";
      }
      out_ << "\n";
      for (const RegisteredVersion& version : claim.versions) {
        if (&version == &latest) continue;
        out_ << "<details><summary>Rule of version " << version.version << "</summary>\n\n```json\n"
             << (version.document.contains("rule") ? version.document["rule"].dump(2) : "{}")
             << "\n```\n\n</details>\n\n";
      }
    }
  }

  void agents_table(const ClaimStatus& status) {
    out_ << "### Agents\n\n";
    out_ << "| job | role | agent | params | verdict | reason | key values | refutes | entry |\n";
    out_ << "|---|---|---|---|---|---|---|---|---|\n";
    for (const JobStatus& job : status.jobs) {
      out_ << "| " << markdown_text(job_label(job)) << " | " << job.role << " | "
           << markdown_text(job.agent) << " | ";
      if (!job.verdict) {
        out_ << " | *no verdict yet* |  |  |  |  |\n";
        continue;
      }
      const VerdictRecord& record = job.verdict->record;
      std::string refutes;
      if (job.role == "skeptic") {
        refutes = job.refutes ? "**yes**" : "no";
        for (const std::string& why : job.refutations) refutes += ": " + markdown_text(why);
      }
      out_ << code(record.params.dump()) << " | **" << markdown_text(record.verdict) << "** | "
           << markdown_text(record.reason) << " | " << lets_text(record.lets) << " | " << refutes
           << " | " << job.verdict->seq << " |\n";
    }
    out_ << "\n";
  }

  // For each job, its series metrics grouped by shared x, one table per group, and
  // its scalar metrics in one line.
  void measurement_tables(const ClaimStatus& status) {
    bool heading = false;
    for (const JobStatus& job : status.jobs) {
      if (!job.verdict || !job.verdict->record.metrics.is_object()) continue;
      const json& metrics = job.verdict->record.metrics;
      std::vector<std::pair<std::string, SeriesView>> series;
      std::vector<std::pair<std::string, std::string>> scalars;
      for (const auto& [name, value] : metrics.items()) {
        if (std::optional<SeriesView> view = series_of(value)) {
          series.emplace_back(name, *view);
        } else {
          scalars.emplace_back(name, json_value_text(value));
        }
      }
      if (series.empty() && scalars.empty()) continue;
      if (!heading) {
        out_ << "### Measurements\n\n";
        heading = true;
      }
      out_ << "#### " << markdown_text(job_label(job)) << "\n\n";
      if (!scalars.empty()) {
        for (std::size_t i = 0; i < scalars.size(); ++i) {
          out_ << (i ? ", " : "") << markdown_text(scalars[i].first) << " = " << scalars[i].second;
        }
        out_ << "\n\n";
      }
      std::vector<bool> done(series.size(), false);
      for (std::size_t i = 0; i < series.size(); ++i) {
        if (done[i]) continue;
        std::vector<std::size_t> columns;
        for (std::size_t j = i; j < series.size(); ++j) {
          if (!done[j] && series[j].second.x == series[i].second.x &&
              series[j].second.x_name == series[i].second.x_name) {
            columns.push_back(j);
            done[j] = true;
          }
        }
        out_ << "| " << markdown_text(series[i].second.x_name) << " |";
        for (std::size_t c : columns) out_ << " " << markdown_text(series[c].first) << " |";
        out_ << "\n|---|";
        for (std::size_t c = 0; c < columns.size(); ++c) out_ << "---|";
        out_ << "\n";
        for (std::size_t row = 0; row < series[i].second.x.size(); ++row) {
          out_ << "| " << number_text(series[i].second.x[row]) << " |";
          for (std::size_t c : columns) out_ << " " << number_text(series[c].second.y[row]) << " |";
          out_ << "\n";
        }
        out_ << "\n";
      }
    }
  }

  void variant_tables(const ClaimStatus& status) {
    bool heading = false;
    for (const JobStatus& job : status.jobs) {
      if (!job.verdict || job.verdict->record.variants.empty()) continue;
      if (!heading) {
        out_ << "### Skeptic variants\n\n"
                "A variant refutes when it reaches the decisive verdict opposite to the "
                "rebuilds' consensus or its `refutes_if` holds; an INCONCLUSIVE variant (the "
                "rule's premise does not hold there) is evidence neither way.\n\n";
        heading = true;
      }
      out_ << "#### " << markdown_text(job_label(job)) << "\n\n";
      out_ << "| variant | params | verdict | reason | key values | refutes_if |\n";
      out_ << "|---|---|---|---|---|---|\n";
      for (const orchestrator::VariantRecord& variant : job.verdict->record.variants) {
        out_ << "| " << markdown_text(variant.label) << " | " << code(variant.params.dump())
             << " | " << markdown_text(variant.verdict) << " | " << markdown_text(variant.reason)
             << " | " << lets_text(variant.lets) << " | " << json_value_text(variant.refutes_if)
             << " |\n";
      }
      out_ << "\n";
    }
  }

  void plot_section(const ClaimStatus& status) {
    std::vector<std::pair<std::string, plot::Figure>> figures = figures_for(status);
    if (figures.empty()) return;
    out_ << "### Plots\n\n";
    for (auto& [file, figure] : figures) {
      const std::string relative = options_.plots_directory + "/" + file;
      out_ << "![" << markdown_text(figure.title) << "](" << relative << ")\n\n";
      plots_.emplace_back(relative, plot::render_svg(figure));
    }
  }

  void provenance_table(const ClaimStatus& status) {
    out_ << "### Provenance\n\n";
    out_ << "| job | agent SHA-256 | model SHA-256 | agent version | host | started | ended | exit "
            "| entry |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const JobStatus& job : status.jobs) {
      if (!job.verdict) continue;
      const orchestrator::Provenance& p = job.verdict->record.provenance;
      out_ << "| " << markdown_text(job_label(job)) << " | " << code(short_hash(p.agent_sha256))
           << " | " << code(short_hash(p.model_sha256)) << " | "
           << markdown_text(p.agent_name + " " + p.agent_version) << " | " << markdown_text(p.host)
           << " | " << markdown_text(p.start_time) << " | " << markdown_text(p.end_time) << " | "
           << p.exit_status << " | " << job.verdict->seq << " |\n";
    }
    out_ << "\nProject commit of the run: ";
    std::vector<std::string> commits;
    for (const JobStatus& job : status.jobs) {
      if (job.verdict) commits.push_back(job.verdict->record.provenance.project_commit);
    }
    std::sort(commits.begin(), commits.end());
    commits.erase(std::unique(commits.begin(), commits.end()), commits.end());
    for (std::size_t i = 0; i < commits.size(); ++i) out_ << (i ? ", " : "") << code(commits[i]);
    out_ << (commits.empty() ? "none yet" : "") << ". Full hashes: `proofline show "
         << markdown_text(status.id) << "`.\n\n";
  }

  void ledger_section() {
    out_ << "## Ledger\n\n";
    out_ << "Tree head when this report was written (RFC 6962 Merkle tree over every entry):\n\n";
    out_ << "- size: " << input_.head.size << "\n";
    out_ << "- root: " << code(to_hex(input_.head.root)) << "\n";
    out_ << "- time: " << markdown_text(input_.head.time) << "\n\n";
    out_ << "A reader holding this report can check that the ledger has only grown since:\n\n";
    out_ << "```sh\nproofline verify --ledger " << input_.ledger_path << " --head "
         << input_.head.size << ":" << to_hex(input_.head.root) << "\n```\n";
    if (input_.checkpoint_note.empty()) return;
    out_ << "\nThe ledger's signed checkpoint (C2SP tlog-checkpoint, Ed25519). Save it as "
         << "`checkpoint.txt`, with the log's verifier key `" << input_.ledger_path
         << ".vkey`; anyone can check that the ledger is an append-only extension of it:\n\n";
    out_ << "```\n" << input_.checkpoint_note << "```\n\n";
    out_ << "```sh\nproofline verify --ledger " << input_.ledger_path
         << " --checkpoint checkpoint.txt --key " << input_.ledger_path << ".vkey\n```\n";
  }

  const ReportInput& input_;
  const ReportOptions& options_;
  std::ostringstream out_;
  std::vector<std::pair<std::string, std::string>> plots_;
};

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

}  // namespace

std::string markdown_text(const std::string& text) {
  std::string safe;
  safe.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    switch (c) {
      case '&':
        safe += "&amp;";
        break;
      case '<':
        safe += "&lt;";
        break;
      case '>':
        safe += "&gt;";
        break;
      case '"':
        safe += "&quot;";
        break;
      case '\r':
        if (i + 1 < text.size() && text[i + 1] == '\n') ++i;
        safe += ' ';
        break;
      case '\n':
        safe += ' ';
        break;
      case '|':
      case '`':
      case '*':
      case '_':
      case '[':
      case ']':
      case '\\':
      case '#':
        safe += '\\';
        safe += c;
        break;
      default:
        safe += c;
    }
  }
  return safe;
}

RenderedReport render_claims_report(const ReportInput& input, const ReportOptions& options) {
  return Writer(input, options).render();
}

void write_claims_report(const std::string& path, const ReportInput& input,
                         const ReportOptions& options) {
  const RenderedReport report = render_claims_report(input, options);
  const std::filesystem::path directory = std::filesystem::path(path).parent_path();
  for (const auto& [relative, svg] : report.plots) {
    const std::filesystem::path plot_path = directory / relative;
    std::error_code error;
    std::filesystem::create_directories(plot_path.parent_path(), error);
    if (error) {
      throw InputError(plot_path.parent_path().string() + ": cannot create: " + error.message());
    }
    write_file_atomically(plot_path.string(), svg);
  }
  write_file_atomically(path, report.markdown);
}

ReportInput gather_report_input(ledger::Ledger& ledger, const orchestrator::PlanOptions& options) {
  ReportInput input;
  input.contents = read_ledger_contents(ledger);
  input.statuses = synthesize(claim_inputs(input.contents, options), input.contents.verdicts);
  orchestrator::throw_unless_ok(ledger.CurrentHead(&input.head));
  input.ledger_path = ledger.path();
  input.generated_time = utc_now();
  input.project_commit = orchestrator::project_commit();
  return input;
}

}  // namespace proofline::report
