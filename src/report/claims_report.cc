#include "src/report/claims_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "src/build_info/build_info.h"
#include "src/common/atomic_file.h"
#include "src/common/error.h"
#include "src/common/parallel_for.h"
#include "src/common/terminal_text.h"
#include "src/plot/svg_plot.h"
#include "src/report/claims_report_facts.h"
#include "src/report/explanation.h"
#include "src/report/report_figures.h"
#include "src/report/report_files.h"

namespace proofline::report {
namespace {

using claims::RegisteredClaim;
using claims::RegisteredVersion;
using claims::VerdictRecord;
using nlohmann::json;

// ---------------------------------------------------------------- formatting

std::string number_text(double value) {
  if (!std::isfinite(value)) return "—";
  return plain_number(value);
}

std::string json_value_text(const json& value) {
  if (value.is_number()) return number_text(value.get<double>());
  if (value.is_object() && value.contains("value") && value.contains("tolerance")) {
    return json_value_text(value["value"]) + " ± " + json_value_text(value["tolerance"]);
  }
  if (value.is_null()) return "—";
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_string()) return markdown_text(value.get<std::string>());
  return markdown_text(value.dump());
}

std::string short_hash(const std::string& hash) { return hash.substr(0, 12); }

// A hash or a time as a token that never wraps: a short, copy-friendly form with the
// full value on hover (the HTML view styles the classes; Markdown shows the text).
std::string hash_code(const std::string& hash) {
  return "<code class=\"hash\" title=\"" + plot::escape_xml(hash) + "\">" +
         plot::escape_xml(short_hash(hash)) + "</code>";
}

std::string time_code(const std::string& time) {
  // "2026-12-13T11:21:28.123456Z" -> "2026-12-13 11:21:28"
  std::string shown = time.substr(0, 19);
  if (shown.size() > 10 && shown[10] == 'T') shown[10] = ' ';
  return "<span class=\"time\" title=\"" + plot::escape_xml(time) + "\">" +
         plot::escape_xml(shown) + "</span>";
}

// The claim's status as a word that reads without colour, in a class per status
// ("status-broken") that the HTML view colours, with the id "status-ID".
std::string status_badge(claims::ClaimState state, const std::string& id) {
  std::string name = to_string(state);
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return "<strong class=\"status status-" + lower + "\" id=\"status-" + plot::escape_xml(id) +
         "\">" + name + "</strong>";
}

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

// `word` as one shell word inside a fenced code block: single-quoted unless plain,
// on one line, with control characters visible (no line can close the fence).
std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                          "0123456789_./-+=:,@") == std::string::npos;
  if (plain) return word;
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return visible_text(quoted + "'");
}

std::string anchor_of(const std::string& id) { return "claim-" + id; }

// Params longer than this leave the agents table for a line under it.
constexpr std::size_t kLongParams = 40;

// Each registered claim by id, built once per report: the sections look claims up
// many times, and a scan per look-up made the report quadratic in the claims.
using ClaimIndex = std::unordered_map<std::string, const RegisteredClaim*>;

ClaimIndex index_claims(const LedgerContents& contents) {
  ClaimIndex index;
  for (const RegisteredClaim& claim : contents.claims) index.emplace(claim.id, &claim);
  return index;
}

// How many claim sections are rendered ahead of the one written, per thread.
constexpr std::size_t kWindowPerThread = 64;

// ----------------------------------------------------------------- sections

class Writer {
 public:
  Writer(const ReportInput& input, const ReportOptions& options, const ClaimIndex& index,
         std::size_t claim_number = 0)
      : input_(input), options_(options), index_(index), claim_number_(claim_number) {}

  // The title, the counts and the summary table.
  ReportPart head() {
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
    // The previous report's ledger size, for the next report's "changed since".
    out_ << "<!-- proofline-ledger-size: " << input_.head.size << " -->\n\n";
    at_a_glance();
    summary();
    return take();
  }

  // The section of one claim, with its plots.
  ReportPart claim(const ClaimStatus& status) {
    claim_section(status);
    return take();
  }

  // The tree head and how to check it.
  ReportPart ledger() {
    ledger_section();
    return take();
  }

 private:
  ReportPart take() {
    ReportPart part{out_.str(), std::move(plots_)};
    out_.str("");
    plots_.clear();
    return part;
  }

  const RegisteredClaim* find_claim(const LedgerContents&, const std::string& id) const {
    const auto found = index_.find(id);
    return found == index_.end() ? nullptr : found->second;
  }

  // Counts by status, and the claims whose status changed since the previous report.
  void at_a_glance() {
    std::map<std::string, int> counts;
    for (const ClaimStatus& status : input_.statuses) ++counts[to_string(status.status)];
    out_ << "**At a glance:** " << input_.statuses.size()
         << (input_.statuses.size() == 1 ? " claim" : " claims");
    for (const char* state : {"CONFIRMED", "BROKEN", "CONTESTED", "INCONCLUSIVE", "INCOMPLETE"}) {
      if (counts.count(state)) out_ << " · " << counts[state] << " " << state;
    }
    int stale = 0;
    for (const ClaimStatus& status : input_.statuses) stale += status.stale ? 1 : 0;
    if (stale) out_ << " · " << stale << " stale";
    out_ << ".\n\n";
    if (!input_.previous_size) return;
    if (input_.changes.empty()) {
      out_ << "No claim changed since the previous report (ledger size " << *input_.previous_size
           << ").\n\n";
      return;
    }
    out_ << "Changed since the previous report (ledger size " << *input_.previous_size << " → "
         << input_.head.size << "):\n\n";
    for (const StatusChange& change : input_.changes) {
      out_ << "- [" << markdown_text(change.id) << "](#" << anchor_of(change.id)
           << "): " << (change.from.empty() ? std::string("new") : markdown_text(change.from))
           << " → " << markdown_text(change.to) << "\n";
    }
    out_ << "\n";
  }

  void summary() {
    // The ancestors column only when some claim declares ancestors.
    bool any_ancestors = false;
    for (const ClaimStatus& status : input_.statuses) any_ancestors |= declares_ancestors(status);
    out_ << "## Summary\n\n";
    out_ << "| claim | status | " << (any_ancestors ? "with ancestors | " : "")
         << "rebuilds | skeptics refuting | stale | origin |\n";
    out_ << (any_ancestors ? "|---|---|---|---|---|---|---|\n" : "|---|---|---|---|---|---|\n");
    for (const ClaimStatus& status : input_.statuses) {
      const RegisteredClaim* claim = find_claim(input_.contents, status.id);
      std::string origin;
      if (claim && claim->latest().document.contains("origin")) {
        origin = json_value_text(claim->latest().document["origin"]);
      }
      out_ << "| [" << markdown_text(status.id) << "](#" << anchor_of(status.id) << ") | "
           << "**" << status.status << "**" << mechanism_suffix(status) << amended_marker(status)
           << " | " << (any_ancestors ? ancestors_cell(status) + " | " : "")
           << markdown_text(status.rebuilds.verdict_name().empty() ? "—"
                                                                   : status.rebuilds.verdict_name())
           << " " << status.rebuilds.agree << "/" << status.rebuilds.total << " | "
           << status.skeptics.refuted << "/" << status.skeptics.total << " | "
           << (status.stale_agent ? "yes, agent"
               : status.stale     ? "yes"
                                  : "no")
           << " | " << origin << " |\n";
    }
    out_ << "\n";
    out_ << design_and_independence_summary(input_.statuses);
    amendment_notes();
  }

  // The lets, then each scalar metric the rule reads: a rule without `let` still
  // shows the values it decided on.
  std::string key_values(const json& lets, const json& metrics) const {
    std::string text = lets_text(lets);
    for (const std::string& name : used_) {
      if (!metrics.is_object() || !metrics.contains(name)) continue;
      const json& value = metrics.at(name);
      if (!value.is_number() && !value.is_null()) continue;  // a series is plotted instead
      text += (text.empty() ? "" : ", ") + markdown_text(name) + " = " + json_value_text(value);
    }
    return text;
  }

  bool declares_ancestors(const ClaimStatus& status) const {
    const RegisteredClaim* claim = find_claim(input_.contents, status.id);
    return claim && claim->latest().document.contains("depends_on") &&
           !claim->latest().document["depends_on"].empty();
  }

  // "yes" / "no" when the claim declares ancestors, "none declared" otherwise.
  std::string ancestors_cell(const ClaimStatus& status) const {
    if (!declares_ancestors(status)) return "none declared";
    return status.ancestors_hold ? "yes" : "no";
  }

  // The status of each earlier version that has verdicts, by the same synthesis.
  std::vector<std::pair<const RegisteredVersion*, std::string>> earlier_statuses(
      const ClaimStatus& status) const {
    std::vector<std::pair<const RegisteredVersion*, std::string>> earlier;
    const RegisteredClaim* claim = find_claim(input_.contents, status.id);
    if (!claim || claim->versions.size() < 2) return earlier;
    const std::vector<RecordedVerdict> verdicts = verdicts_of(input_.contents, status.id);
    for (const RegisteredVersion& version : claim->versions) {
      if (&version == &claim->latest()) continue;
      bool judged = false;
      for (const RecordedVerdict& verdict : verdicts) {
        judged = judged || (verdict.record.claim_version == version.version &&
                            verdict.record.claim_hash == version.hash);
      }
      if (!judged) continue;
      try {
        ClaimInput old;
        old.claim = claims::claim_from_registered(*claim, version);
        old.version = version.version;
        earlier.emplace_back(&version, to_string(synthesize({old}, verdicts).front().status));
      } catch (const InputError&) {
        // The frozen text does not compile under this build's rules (a RuleError);
        // anything else (a bug, the environment) is not this version's fault.
        earlier.emplace_back(&version, "(rule no longer compiles)");
      }
    }
    return earlier;
  }

  std::string amended_marker(const ClaimStatus& status) const {
    return earlier_statuses(status).empty() ? "" : " (amended after a verdict)";
  }

  void amendment_notes() {
    bool any = false;
    for (const ClaimStatus& status : input_.statuses) {
      const auto earlier = earlier_statuses(status);
      if (earlier.empty()) continue;
      if (!any) out_ << "Amended after a verdict:\n\n";
      any = true;
      const RegisteredClaim* claim = find_claim(input_.contents, status.id);
      out_ << "- " << markdown_text(status.id) << " is at version " << status.version << " ("
           << status.status << ", reason: " << markdown_text(claim->latest().reason)
           << "); earlier:";
      for (const auto& [version, old_status] : earlier) {
        out_ << " version " << version->version << " was " << old_status << ";";
      }
      out_ << " every version's verdicts stay in the ledger.\n";
    }
    if (any) out_ << "\n";
  }

  // Whether the verdict's agent is the build recorded at registration: "" when it is or
  // when the registration recorded no identity for it.
  static std::string registered_build_note(const ClaimStatus& status, const JobStatus& job,
                                           const std::string& agent_sha256) {
    const std::string at =
        std::string(job.role == claims::Role::kRebuild ? "$.rebuilds[" : "$.skeptics[") +
        std::to_string(job.roster_index) + "].agent";
    for (const claims::AgentCheck& check : status.agents) {
      if (check.at == at && check.registered && check.registered->sha256 != agent_sha256) {
        return " (not the registered " + hash_code(check.registered->sha256) + ")";
      }
    }
    return "";
  }

  void claim_section(const ClaimStatus& status) {
    const RegisteredClaim* claim = find_claim(input_.contents, status.id);
    const json document = claim ? claim->latest().document : json::object();
    const std::string title =
        document.contains("title") && document["title"].is_string() ? document["title"] : "";
    out_ << "<a id=\"" << anchor_of(status.id) << "\"></a>\n\n";
    out_ << "## " << markdown_text(status.id) << ": " << markdown_text(title)
         << " <a class=\"permalink\" href=\"#" << anchor_of(status.id)
         << "\" title=\"Link to this claim\">¶</a>\n\n";
    out_ << status_badge(status.status, status.id) << mechanism_suffix(status) << " — rebuilds "
         << markdown_text(status.rebuilds.verdict_name().empty() ? "none"
                                                                 : status.rebuilds.verdict_name())
         << " " << status.rebuilds.agree << "/" << status.rebuilds.total << ", skeptics refuting "
         << status.skeptics.refuted << "/" << status.skeptics.total << ", version "
         << status.version << (status.stale ? ", **stale**" : "")
         << (status.stale_agent ? " (an agent moved or changed since registration)" : "")
         << ".\n\n";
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
    // The rule the claim loader compiled for the input, else compiled from the ledger.
    const auto compiled = input_.claims.find(status.id);
    if (compiled != input_.claims.end() && compiled->second.compiled) {
      rule_ = compiled->second.compiled->rule;
    } else {
      rule_ = claim ? rule_of(*claim, claim->latest()) : std::nullopt;
    }
    used_ = rule_ ? rule_->metrics_used() : std::vector<std::string>{};
    if (claim) rule_section(*claim);
    out_ << prior_knowledge_section(status);
    why_section(status);
    agents_table(status);
    out_ << independence_section(status);
    measurement_tables(status);
    variant_tables(status);
    if (options_.plots) plot_section(status);
    provenance_table(status);
  }

  void rule_section(const RegisteredClaim& claim) {
    const RegisteredVersion& latest = claim.latest();
    out_ << "### Rule\n\n";
    out_ << "Version " << latest.version << ", registered " << time_code(latest.time)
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
        out_ << "| " << version.version << " | " << time_code(version.time) << " | "
             << hash_code(version.hash) << " | " << markdown_text(version.reason) << " | "
             << (version.previous_hash.empty() ? "—" : hash_code(version.previous_hash)) << " |\n";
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

  // Each job's comparisons with both sides and margins; a skeptic by its variants.
  void why_section(const ClaimStatus& status) {
    bool heading = false;
    for (const JobStatus& job : status.jobs) {
      if (!job.verdict) continue;
      const VerdictRecord& record = job.verdict->record;
      if (!heading) {
        out_ << "### Why\n\n";
        heading = true;
      }
      out_ << "- " << markdown_text(job_label(job)) << ": ";
      if (job.role == claims::Role::kSkeptic && !record.variants.empty()) {
        out_ << markdown_text(variants_summary(record))
             << "; refutes: " << (job.refutes ? "**yes**" : "no");
        for (const std::string& why : job.refutations) out_ << " (" << markdown_text(why) << ")";
        out_ << "\n";
        continue;
      }
      out_ << "**" << markdown_text(claims::to_string(record.verdict)) << "**";
      if (record.verdict == claims::Verdict::kError) {
        out_ << " — " << markdown_text(record.reason) << "\n";
        continue;
      }
      if (rule_) {
        for (const std::string& text : branch_texts(*rule_, record.metrics)) {
          out_ << "; " << markdown_text(text);
        }
      }
      if (job.role == claims::Role::kSkeptic)
        out_ << "; refutes: " << (job.refutes ? "**yes**" : "no");
      out_ << "\n";
    }
    if (heading) out_ << "\n";
  }

  void agents_table(const ClaimStatus& status) {
    out_ << "### Agents\n\n";
    out_ << "| job | role | agent | params | verdict | reason | key values | refutes | entry |\n";
    out_ << "|---|---|---|---|---|---|---|---|---|\n";
    std::vector<std::pair<std::string, std::string>> long_params;
    for (const JobStatus& job : status.jobs) {
      out_ << "| " << markdown_text(job_label(job)) << " | " << job.role << " | "
           << markdown_text(job.agent) << " | ";
      if (!job.verdict) {
        out_ << " | *no verdict yet* |  |  |  |  |\n";
        continue;
      }
      const VerdictRecord& record = job.verdict->record;
      std::string refutes;
      if (job.role == claims::Role::kSkeptic) {
        refutes = job.refutes ? "**yes**" : "no";
        for (const std::string& why : job.refutations) refutes += ": " + markdown_text(why);
      }
      const std::string params = record.params.dump();
      if (params.size() > kLongParams) long_params.emplace_back(job_label(job), params);
      const std::string verdict =
          job.role == claims::Role::kSkeptic && !record.variants.empty()
              ? markdown_text(variants_summary(record))
              : "**" + markdown_text(claims::to_string(record.verdict)) + "**";
      out_ << (params.size() > kLongParams ? std::string("see below") : code(params)) << " | "
           << verdict << " | " << markdown_text(needed_reason(record.reason, used_)) << " | "
           << key_values(record.lets, record.metrics) << " | " << refutes << " | "
           << job.verdict->seq << " |\n";
    }
    out_ << "\n";
    for (const auto& [label, params] : long_params) {
      out_ << "Params of " << markdown_text(label) << ": " << code(params) << "\n\n";
    }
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
      if (const std::string note = resolution_note(metrics); !note.empty()) out_ << note << "\n\n";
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
      for (const claims::VariantRecord& variant : job.verdict->record.variants) {
        out_ << "| " << markdown_text(variant.label) << " | " << code(variant.params.dump())
             << " | " << markdown_text(claims::to_string(variant.verdict)) << " | "
             << markdown_text(needed_reason(variant.reason, used_)) << " | "
             << key_values(variant.lets, variant.metrics) << " | "
             << (variant.refutes_if ? (*variant.refutes_if ? "true" : "false") : "—") << " |\n";
      }
      out_ << "\n";
    }
  }

  void plot_section(const ClaimStatus& status) {
    const RegisteredClaim* claim = find_claim(input_.contents, status.id);
    ReportSection section;
    rules::MetricDeclarations metrics;
    if (const auto compiled = input_.claims.find(status.id); compiled != input_.claims.end()) {
      section = compiled->second.report;  // parsed once, by the claim loader
      metrics = compiled->second.metrics;
    } else if (claim) {
      const std::string origin =
          "ledger entry " + std::to_string(claim->latest().seq) + " (claim \"" + claim->id + "\")";
      section = report_section_of(claim->latest().document, origin);
      metrics = metrics_of(claim->latest().document);
    }
    std::vector<NamedFigure> figures = figures_for(status, section, metrics);
    if (figures.empty()) return;
    out_ << "### Plots\n\n";
    for (const auto& [file, figure] : figures) {
      const std::string relative = options_.plots_directory + "/" + file;
      if (options_.inline_plots) {  // an HTML block: it runs to the next blank line
        std::string svg = plot::render_svg(figure);
        svg.erase(0, svg.find("<svg"));
        std::string compact;  // no blank line may end the block early
        for (char c : svg) compact += c == '\n' ? ' ' : c;
        // Ids are per document in HTML: each plot's get a prefix of their own.
        const std::string prefix = "plot" + std::to_string(claim_number_) + "-" +
                                   std::to_string(++inline_plot_count_) + "-";
        for (const std::string& from : {std::string("id=\""), std::string("url(#")}) {
          for (std::size_t at = compact.find(from); at != std::string::npos;
               at = compact.find(from, at + from.size() + prefix.size())) {
            compact.insert(at + from.size(), prefix);
          }
        }
        out_ << "<div class=\"plot\" role=\"img\" aria-label=\"" << plot::escape_xml(figure.title)
             << "\">" << compact << "</div>\n\n";
        continue;
      }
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
      const claims::Provenance& p = job.verdict->record.provenance;
      // A job shows a model only when it has one: it names it, or it is a built agent
      // (which reads the default robot model); a user's own agent gets none shown.
      const bool has_model =
          job.verdict->record.params.contains("model") || job.agent.find('/') == std::string::npos;
      out_ << "| " << markdown_text(job_label(job)) << " | " << hash_code(p.agent_sha256)
           << registered_build_note(status, job, p.agent_sha256) << " | "
           << (has_model && !p.model_sha256.empty() ? hash_code(p.model_sha256) : "—") << " | "
           << markdown_text(p.agent_name + " " + p.agent_version) << " | " << markdown_text(p.host)
           << " | " << time_code(p.start_time) << " | " << time_code(p.end_time) << " | "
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
    out_ << (commits.empty() ? "none yet" : "") << ".";
    std::vector<std::string> claim_commits;
    for (const JobStatus& job : status.jobs) {
      if (job.verdict && !job.verdict->record.provenance.claim_commit.empty()) {
        claim_commits.push_back(job.verdict->record.provenance.claim_commit);
      }
    }
    std::sort(claim_commits.begin(), claim_commits.end());
    claim_commits.erase(std::unique(claim_commits.begin(), claim_commits.end()),
                        claim_commits.end());
    if (!claim_commits.empty()) {
      out_ << " Commit of the claim's own repository: ";
      for (std::size_t i = 0; i < claim_commits.size(); ++i) {
        out_ << (i ? ", " : "") << code(claim_commits[i]);
      }
      out_ << ".";
    }
    out_ << " Full hashes: `proofline show " << markdown_text(status.id) << "`.\n\n";
  }

  void ledger_section() {
    out_ << "## Ledger\n\n";
    out_ << "Tree head when this report was written (RFC 6962 Merkle tree over every entry):\n\n";
    out_ << "- size: " << input_.head.size << "\n";
    out_ << "- root: " << code(to_hex(input_.head.root)) << "\n";
    out_ << "- time: " << markdown_text(input_.head.time) << "\n\n";
    out_ << "A reader holding this report can check that the ledger has only grown since:\n\n";
    const std::string ledger = shell_word(input_.ledger_path);
    out_ << "```sh\nproofline verify --ledger " << ledger << " --head " << input_.head.size << ":"
         << to_hex(input_.head.root) << "\n```\n";
    if (input_.checkpoint_note.empty()) return;
    out_ << "\nThe ledger's signed checkpoint (C2SP tlog-checkpoint, Ed25519). Save it as "
         << "`checkpoint.txt`, with the log's verifier key " << code(input_.ledger_path + ".vkey")
         << "; anyone can check that the ledger is an append-only extension of it:\n\n";
    out_ << "```\n" << visible_text(input_.checkpoint_note, Lines::kKeep) << "```\n\n";
    out_ << "```sh\nproofline verify --ledger " << ledger << " --checkpoint checkpoint.txt --key "
         << shell_word(input_.ledger_path + ".vkey") << "\n```\n";
  }

  const ReportInput& input_;
  const ReportOptions& options_;
  const ClaimIndex& index_;
  std::size_t claim_number_;  // 1-based place of the claim written; its plots' id prefix
  std::ostringstream out_;
  std::vector<std::pair<std::string, std::string>> plots_;
  int inline_plot_count_ = 0;
  std::optional<rules::Rule> rule_;  // the claim being written's rule
  std::vector<std::string> used_;    // the metrics that rule reads
};

}  // namespace

std::string markdown_text(const std::string& raw) {
  // Line breaks become spaces first; what is left that could steer a terminal or
  // reorder the line is made visible (src/common/terminal_text.h).
  std::string spaced;
  spaced.reserve(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] == '\r' && i + 1 < raw.size() && raw[i + 1] == '\n') continue;
    spaced += raw[i] == '\r' || raw[i] == '\n' ? ' ' : raw[i];
  }
  const std::string text = visible_text(spaced);
  std::string safe;
  safe.reserve(text.size());
  for (const char c : text) {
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

void render_report_parts(const ReportInput& input, const ReportOptions& options,
                         const std::function<void(ReportPart&)>& emit,
                         const std::function<void(ReportPart&)>& convert) {
  const ClaimIndex index = index_claims(input.contents);
  ReportPart head = Writer(input, options, index).head();
  if (convert) convert(head);
  emit(head);
  const std::size_t threads = thread_count(options.threads);
  const std::vector<ClaimStatus>& statuses = input.statuses;
  const std::size_t window = threads * kWindowPerThread;
  std::vector<ReportPart> parts;
  for (std::size_t begin = 0; begin < statuses.size(); begin += window) {
    const std::size_t end = std::min(statuses.size(), begin + window);
    parts.assign(end - begin, ReportPart{});
    parallel_for(begin, end, threads, [&](std::size_t i) {
      ReportPart part = Writer(input, options, index, i + 1).claim(statuses[i]);
      if (convert) convert(part);
      parts[i - begin] = std::move(part);
    });
    for (ReportPart& part : parts) emit(part);
  }
  ReportPart ledger = Writer(input, options, index).ledger();
  if (convert) convert(ledger);
  emit(ledger);
}

RenderedReport render_claims_report(const ReportInput& input, const ReportOptions& options) {
  RenderedReport report;
  render_report_parts(input, options, [&](ReportPart& part) {
    report.markdown += part.markdown;
    for (auto& plot : part.plots) report.plots.push_back(std::move(plot));
  });
  return report;
}

ReportFiles write_claims_report(const std::string& path, const ReportInput& input,
                                const ReportOptions& options) {
  const std::filesystem::path directory = std::filesystem::path(path).parent_path();
  OutputFiles files;
  files.open_main(path);
  ReportFiles counts;
  render_report_parts(input, options, [&](ReportPart& part) {
    files.write_main(part.markdown);
    for (const auto& [relative, svg] : part.plots) {
      ++counts.plots;
      files.stage((directory / relative).string(), svg);
    }
  });
  counts.plots_written = files.written();
  files.commit();
  return counts;
}

}  // namespace proofline::report
