#include "src/orchestrator/judge.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "src/common/last_line.h"
#include "src/common/utc_time.h"
#include "src/orchestrator/resolution.h"

namespace proofline::orchestrator {
namespace {

using nlohmann::json;

json lets_json(const std::map<std::string, double>& lets) {
  json out = json::object();
  for (const auto& [name, value] : lets) out[name] = std::isfinite(value) ? json(value) : json();
  return out;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

// Names only the missing metrics the rule reads: the others cannot matter.
std::string with_missing(std::string reason, const std::vector<std::string>& missing,
                         const rules::Rule& rule) {
  const std::vector<std::string> used = rule.metrics_used();
  std::vector<std::string> needed;
  for (const std::string& name : missing) {
    if (std::find(used.begin(), used.end(), name) != used.end()) needed.push_back(name);
  }
  if (needed.empty()) return reason;
  return reason + " (not reported: " + joined(needed) + ")";
}

std::string seconds_text(std::chrono::milliseconds duration) {
  std::ostringstream out;
  out << duration.count() / 1000.0 << "s";
  return out.str();
}

// The reason names the last non-empty line of the stderr tail whole: the tail the
// runner keeps (ProcessSpec::stderr_tail_limit) is what bounds it.
std::string with_stderr(std::string reason, const ProcessResult& run) {
  const std::string line = last_line(run.stderr_tail);
  return line.empty() ? reason : reason + "; stderr: " + line;
}

std::string signal_text(int sig) {
  const char* abbreviation = ::sigabbrev_np(sig);
  const char* description = ::strsignal(sig);
  std::string out = abbreviation ? std::string("SIG") + abbreviation : std::to_string(sig);
  if (description) out += std::string(" (") + description + ")";
  return out;
}

// The frozen rule (and the skeptic's refutes_if) on one set of metrics, stored in
// `judged`: the job's own record or one of its variants.
template <typename Judged>
void judge_metrics(const JudgeContext& context, const ReportedMetrics& metrics, Judged* judged) {
  const rules::Rule& rule = *context.rule;
  const rules::RuleVerdict verdict = rule.evaluate(metrics.values);
  judged->verdict = claims::verdict_of(verdict.decision);
  judged->reason = with_missing(verdict.reason, metrics.missing, rule);
  judged->lets = lets_json(verdict.lets);
  judged->within_resolution = nullptr;
  judged->refutes_if_within_resolution = nullptr;
  // A decisive verdict that a value within the stated resolutions would change is
  // not decisive (docs/design.md §5 "Decided within resolution").
  if (verdict.decision != rules::Decision::kInconclusive) {
    if (const auto flip = rule_flip_within_resolution(rule, metrics, verdict.decision)) {
      const std::string decision = rules::to_string(verdict.decision);
      judged->verdict = claims::Verdict::kInconclusive;
      judged->reason = "decided within resolution: the rule gives " + decision + " (" +
                       judged->reason + "), but with " + flip->perturbation + " it gives " +
                       flip->outcome;
      judged->within_resolution = {
          {"decision", decision}, {"perturbation", flip->perturbation}, {"outcome", flip->outcome}};
    }
  }
  if (context.refutes_if) {
    const rules::Truth truth = rule.evaluate(*context.refutes_if, metrics.values);
    judged->refutes_if = truth.value;
    if (truth.value == std::optional<bool>(true)) {
      if (const auto flip = condition_flip_within_resolution(rule, *context.refutes_if, metrics)) {
        judged->refutes_if.reset();  // holds only within resolution: it does not refute
        judged->refutes_if_within_resolution = {{"perturbation", flip->perturbation},
                                                {"outcome", flip->outcome}};
      }
    }
  }
}

// Agents may write any bytes to stderr, and the tail may cut a character in two;
// the ledger stores only valid UTF-8, so invalid sequences become U+FFFD.
std::string valid_utf8(const std::string& text) {
  const std::string quoted = json(text).dump(-1, ' ', false, json::error_handler_t::replace);
  return json::parse(quoted).get<std::string>();
}

}  // namespace

claims::VerdictRecord error_record(std::string reason, claims::VerdictRecord record) {
  record.verdict = claims::Verdict::kError;
  record.reason = std::move(reason);
  record.lets = json::object();
  record.metrics = json::object();
  record.variants.clear();
  record.checks.clear();
  record.refutes_if.reset();
  record.within_resolution = nullptr;
  record.refutes_if_within_resolution = nullptr;
  record.notes = nullptr;
  return record;
}

claims::VerdictRecord judge_result(const JudgeContext& context, const ResultDocument& result,
                                   claims::VerdictRecord record) {
  record.provenance.agent_name = result.agent_name;
  record.provenance.agent_version = result.agent_version;
  record.provenance.computing_path = result.computing_path;
  record.metrics = result.metrics.json;
  record.checks = result.checks;
  record.notes = result.notes;

  const bool has_top_level = !result.metrics.json.empty();
  if (has_top_level || result.variants.empty()) judge_metrics(context, result.metrics, &record);

  std::map<claims::Verdict, int> counts;
  record.variants.clear();
  for (const ReportedVariant& reported : result.variants) {
    claims::VariantRecord variant;
    variant.label = reported.label;
    variant.params = reported.params;
    variant.metrics = reported.metrics.json;
    judge_metrics(context, reported.metrics, &variant);
    ++counts[variant.verdict];
    record.variants.push_back(std::move(variant));
  }

  if (!has_top_level && !result.variants.empty()) {
    // Only variants: no decision of its own; the synthesis weighs the variants.
    record.verdict = claims::Verdict::kInconclusive;
    record.reason = "no top-level metrics; " + std::to_string(result.variants.size()) +
                    " variants judged: " + std::to_string(counts[claims::Verdict::kConfirmed]) +
                    " CONFIRMED, " + std::to_string(counts[claims::Verdict::kBroken]) +
                    " BROKEN, " + std::to_string(counts[claims::Verdict::kInconclusive]) +
                    " INCONCLUSIVE";
    record.lets = json::object();
  }
  return record;
}

std::string failure_reason(const ProcessResult& run) {
  switch (run.termination) {
    case Termination::kSpawnFailed:
      return run.error;
    case Termination::kTimedOut:
      return with_stderr("timed out after " + seconds_text(run.timeout), run);
    case Termination::kOutputLimit:
      return "result document exceeds " + std::to_string(run.stdout_limit) + " bytes";
    case Termination::kCancelled:
      return "cancelled: the run was interrupted";
    case Termination::kSignaled:
      return with_stderr("killed by signal " + signal_text(run.signal), run);
    case Termination::kExited:
      if (run.exit_code != 0)
        return with_stderr("exited with status " + std::to_string(run.exit_code), run);
      return "";
  }
  return "unknown termination";
}

claims::VerdictRecord judge_run(const JudgeContext& context, const ProcessResult& run,
                                claims::VerdictRecord record) {
  record.provenance.exit_status = run.exit_status();
  record.provenance.start_time = utc_iso8601(run.start_time);
  record.provenance.end_time = utc_iso8601(run.end_time);
  record.provenance.stderr_tail = valid_utf8(run.stderr_tail);

  const std::string failure = valid_utf8(failure_reason(run));
  if (!failure.empty()) return error_record(failure, std::move(record));
  try {
    const ResultDocument result = parse_result_document(run.stdout_text, *context.declared);
    return judge_result(context, result, std::move(record));
  } catch (const ProtocolError& error) {
    return error_record(valid_utf8(error.what()), std::move(record));
  } catch (const std::exception& error) {
    // Whatever else the JSON layer or the rule throws on hostile output costs this
    // job alone (PROTOCOL §5).
    return error_record(valid_utf8(std::string("agent stdout: cannot be judged: ") + error.what()),
                        std::move(record));
  }
}

std::string with_job_paths_named(
    std::string reason, const std::vector<std::pair<std::string, std::string>>& job_paths) {
  for (const auto& [path, shown] : job_paths) {
    if (path.empty()) continue;
    for (std::size_t at = reason.find(path); at != std::string::npos;
         at = reason.find(path, at + shown.size()))
      reason.replace(at, path.size(), shown);
  }
  return reason;
}

}  // namespace proofline::orchestrator
