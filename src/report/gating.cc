#include "src/report/gating.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>

#include "src/common/error.h"
#include "src/common/nearest_word.h"
#include "src/plot/svg_plot.h"

namespace proofline::report {
namespace {

// plot::escape_xml makes control characters visible: XML 1.0 cannot hold them.
std::string xml_text(const std::string& text) { return plot::escape_xml(text); }

}  // namespace

const std::vector<std::string>& gate_states() {
  static const std::vector<std::string> states = {"CONFIRMED", "BROKEN",     "INCONCLUSIVE",
                                                  "CONTESTED", "INCOMPLETE", "STALE"};
  return states;
}

std::set<std::string> parse_gate(const std::vector<std::string>& words) {
  std::set<std::string> gate;
  const std::vector<std::string>& known = gate_states();
  for (const std::string& word : words) {
    if (word.empty()) continue;
    std::string upper = word;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    bool found = false;
    for (const std::string& state : known) found = found || state == upper;
    if (!found) {
      std::string list;
      for (const std::string& state : known) list += (list.empty() ? "" : ", ") + state;
      throw InputError("--fail-on: expected a comma-separated list of " + list + " (any case), " +
                       "found '" + word + "'" + did_you_mean(upper, known));
    }
    gate.insert(upper);
  }
  return gate;
}

std::vector<std::string> failed_states(const ClaimStatus& status,
                                       const std::set<std::string>& gate) {
  std::vector<std::string> states;
  if (gate.count(to_string(status.status))) states.push_back(to_string(status.status));
  if (status.stale && gate.count("STALE")) states.push_back("STALE");
  return states;
}

namespace {

// Seconds since the epoch of "2026-12-13T11:21:28.123456Z"; NaN when it is not that.
double epoch_seconds(const std::string& text) {
  std::tm tm{};
  int consumed = 0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%n", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &consumed) != 6) {
    return std::nan("");
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  double fraction = 0;
  if (text[consumed] == '.') fraction = std::strtod(text.c_str() + consumed, nullptr);
  return static_cast<double>(::timegm(&tm)) + fraction;
}

// How long the agents of the verdicts that decide the status ran, in seconds.
double job_seconds(const ClaimStatus& status) {
  double total = 0;
  for (const JobStatus& job : status.jobs) {
    if (!job.verdict) continue;
    const claims::Provenance& p = job.verdict->record.provenance;
    const double seconds = epoch_seconds(p.end_time) - epoch_seconds(p.start_time);
    if (std::isfinite(seconds) && seconds > 0) total += seconds;
  }
  return total;
}

std::string seconds_attribute(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", seconds);
  return buffer;
}

// Why the claim is in `state`: the staleness for STALE, else the synthesis' reason.
std::string state_reason(const ClaimStatus& status, const std::string& state) {
  const std::vector<std::string>& reasons =
      state == "STALE" ? status.stale_reasons : status.reasons;
  return reasons.empty() ? "" : reasons.front();
}

}  // namespace

std::string junit_xml(const std::vector<ClaimStatus>& statuses, const std::set<std::string>& gate,
                      const JunitContext& context) {
  int failures = 0;
  int errors = 0;
  double suite_seconds = 0;
  std::ostringstream cases;
  for (const ClaimStatus& status : statuses) {
    const std::vector<std::string> failed = failed_states(status, gate);
    const double seconds = job_seconds(status);
    suite_seconds += seconds;
    cases << "    <testcase classname=\"proofline.claims\" name=\"" << xml_text(status.id)
          << "\" time=\"" << seconds_attribute(seconds) << "\">\n";
    std::ostringstream detail;
    detail << "status " << status.status << " (version " << status.version << ")"
           << (status.stale ? ", stale" : "") << "\n";
    const auto hash = context.claim_hashes.find(status.id);
    if (hash != context.claim_hashes.end()) detail << "claim sha256 " << hash->second << "\n";
    for (const std::string& reason : status.reasons) detail << "why: " << reason << "\n";
    for (const std::string& reason : status.stale_reasons) detail << "stale: " << reason << "\n";
    if (!failed.empty()) {
      std::string message = status.id + " is ";
      for (std::size_t i = 0; i < failed.size(); ++i) {
        const std::string why = state_reason(status, failed[i]);
        message += (i ? "; " : "") + failed[i] + (why.empty() ? "" : ": " + why);
      }
      // An agent that failed or never reported is an error of the run, as pytest
      // counts a test that could not run; a verdict against the claim is a failure.
      const bool error = failed.front() == "INCOMPLETE";
      const char* element = error ? "error" : "failure";
      ++(error ? errors : failures);
      cases << "      <" << element << " message=\"" << xml_text(message) << "\" type=\""
            << xml_text(failed.front()) << "\">" << xml_text(detail.str()) << "</" << element
            << ">\n";
    } else {
      cases << "      <system-out>" << xml_text(detail.str()) << "</system-out>\n";
    }
    cases << "    </testcase>\n";
  }
  std::ostringstream properties;
  auto property = [&](const std::string& name, const std::string& value) {
    properties << "      <property name=\"" << xml_text(name) << "\" value=\"" << xml_text(value)
               << "\"/>\n";
  };
  if (!context.version.empty()) property("proofline.version", context.version);
  if (!context.ledger_head.empty()) property("ledger.head", context.ledger_head);
  for (const ClaimStatus& status : statuses) {
    const auto hash = context.claim_hashes.find(status.id);
    if (hash != context.claim_hashes.end())
      property("claim." + status.id + ".sha256", hash->second);
    property("claim." + status.id + ".version", std::to_string(status.version));
  }
  const std::string counts = "tests=\"" + std::to_string(statuses.size()) + "\" failures=\"" +
                             std::to_string(failures) + "\" errors=\"" + std::to_string(errors) +
                             "\"";
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<testsuites name=\"proofline\" " << counts << " time=\""
      << seconds_attribute(suite_seconds) << "\">\n"
      << "  <testsuite name=\"proofline\" " << counts << " skipped=\"0\" time=\""
      << seconds_attribute(suite_seconds) << "\""
      << (context.timestamp.empty() ? "" : " timestamp=\"" + xml_text(context.timestamp) + "\"")
      << ">\n"
      << (properties.str().empty()
              ? ""
              : "    <properties>\n" + properties.str() + "    </properties>\n")
      << cases.str() << "  </testsuite>\n</testsuites>\n";
  return xml.str();
}

}  // namespace proofline::report
