#include "src/report/gating.h"

#include <sstream>

#include "src/common/input_error.h"
#include "src/plot/svg_plot.h"

namespace proofline::report {
namespace {

// XML 1.0 cannot hold most control characters even as references.
std::string xml_text(const std::string& text) {
  std::string clean;
  for (char c : text) {
    const bool control = static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n';
    clean += control ? '?' : c;
  }
  return plot::escape_xml(clean);
}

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
    bool found = false;
    for (const std::string& state : known) found = found || state == word;
    if (!found) {
      std::string list;
      for (const std::string& state : known) list += (list.empty() ? "" : ", ") + state;
      throw InputError("--fail-on: expected a comma-separated list of " + list + ", found '" +
                       word + "'");
    }
    gate.insert(word);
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

std::string junit_xml(const std::vector<ClaimStatus>& statuses, const std::set<std::string>& gate) {
  int failures = 0;
  std::ostringstream cases;
  for (const ClaimStatus& status : statuses) {
    const std::vector<std::string> failed = failed_states(status, gate);
    cases << "    <testcase classname=\"proofline.claims\" name=\"" << xml_text(status.id)
          << "\" time=\"0\">\n";
    std::ostringstream detail;
    detail << "status " << status.status << " (version " << status.version << ")"
           << (status.stale ? ", stale" : "") << "\n";
    for (const std::string& reason : status.reasons) detail << "why: " << reason << "\n";
    for (const std::string& reason : status.stale_reasons) detail << "stale: " << reason << "\n";
    if (!failed.empty()) {
      ++failures;
      std::string states;
      for (const std::string& state : failed) states += (states.empty() ? "" : ", ") + state;
      std::string message = status.id + " is " + states;
      if (!status.reasons.empty()) message += ": " + status.reasons.front();
      cases << "      <failure message=\"" << xml_text(message) << "\" type=\""
            << xml_text(failed.front()) << "\">" << xml_text(detail.str()) << "</failure>\n";
    } else {
      cases << "      <system-out>" << xml_text(detail.str()) << "</system-out>\n";
    }
    cases << "    </testcase>\n";
  }
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<testsuites name=\"proofline\" tests=\"" << statuses.size() << "\" failures=\""
      << failures << "\" errors=\"0\">\n"
      << "  <testsuite name=\"proofline\" tests=\"" << statuses.size() << "\" failures=\""
      << failures << "\" errors=\"0\" skipped=\"0\" time=\"0\">\n"
      << cases.str() << "  </testsuite>\n</testsuites>\n";
  return xml.str();
}

}  // namespace proofline::report
