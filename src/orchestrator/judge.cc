#include "src/orchestrator/judge.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

namespace proofline::orchestrator {
namespace {

using nlohmann::json;

constexpr std::size_t kStderrLineInReason = 200;

json lets_json(const std::map<std::string, double>& lets) {
  json out = json::object();
  for (const auto& [name, value] : lets) out[name] = std::isfinite(value) ? json(value) : json();
  return out;
}

json truth_json(const rules::Truth& truth) { return truth.value ? json(*truth.value) : json(); }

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

// The last non-empty line of the stderr tail, shortened, for one-line reasons.
std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return "";
  const std::size_t begin = text.rfind('\n', end);
  std::string line = text.substr(begin == std::string::npos ? 0 : begin + 1,
                                 end - (begin == std::string::npos ? 0 : begin + 1) + 1);
  if (line.size() > kStderrLineInReason) line = line.substr(0, kStderrLineInReason) + "...";
  return line;
}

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

std::string iso_utc(std::chrono::system_clock::time_point time) {
  const auto micros =
      std::chrono::duration_cast<std::chrono::microseconds>(time.time_since_epoch()).count();
  const std::time_t seconds = static_cast<std::time_t>(micros / 1000000);
  std::tm utc{};
  ::gmtime_r(&seconds, &utc);
  char text[96];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%06lldZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<long long>(micros % 1000000));
  return text;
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
  record.refutes_if = nullptr;
  record.notes = nullptr;
  return record;
}

claims::VerdictRecord judge_result(const JudgeContext& context, const ResultDocument& result,
                                   claims::VerdictRecord record) {
  const rules::Rule& rule = *context.rule;
  record.provenance.agent_name = result.agent_name;
  record.provenance.agent_version = result.agent_version;
  record.metrics = result.metrics.json;
  record.checks = result.checks;
  record.notes = result.notes;

  const bool has_top_level = !result.metrics.json.empty();
  if (has_top_level || result.variants.empty()) {
    const rules::RuleVerdict verdict = rule.evaluate(result.metrics.values);
    record.verdict = claims::verdict_of(verdict.decision);
    record.reason = with_missing(verdict.reason, result.metrics.missing, rule);
    record.lets = lets_json(verdict.lets);
    if (context.refutes_if)
      record.refutes_if = truth_json(rule.evaluate(*context.refutes_if, result.metrics.values));
  }

  std::map<claims::Verdict, int> counts;
  record.variants.clear();
  for (const ReportedVariant& reported : result.variants) {
    claims::VariantRecord variant;
    variant.label = reported.label;
    variant.params = reported.params;
    variant.metrics = reported.metrics.json;
    const rules::RuleVerdict verdict = rule.evaluate(reported.metrics.values);
    variant.verdict = claims::verdict_of(verdict.decision);
    variant.reason = with_missing(verdict.reason, reported.metrics.missing, rule);
    variant.lets = lets_json(verdict.lets);
    if (context.refutes_if)
      variant.refutes_if = truth_json(rule.evaluate(*context.refutes_if, reported.metrics.values));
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
  record.provenance.start_time = iso_utc(run.start_time);
  record.provenance.end_time = iso_utc(run.end_time);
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

}  // namespace proofline::orchestrator
