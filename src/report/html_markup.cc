#include "src/report/html_markup.h"

#include <array>
#include <string_view>

namespace proofline::report {

std::string classify_statuses(const std::string& html) {
  struct Status {
    std::string_view name, classed;
  };
  static constexpr std::array<Status, 5> kStatuses = {{
      {"CONFIRMED", "<strong class=\"status status-confirmed\">CONFIRMED</strong>"},
      {"BROKEN", "<strong class=\"status status-broken\">BROKEN</strong>"},
      {"CONTESTED", "<strong class=\"status status-contested\">CONTESTED</strong>"},
      {"INCONCLUSIVE", "<strong class=\"status status-inconclusive\">INCONCLUSIVE</strong>"},
      {"INCOMPLETE", "<strong class=\"status status-incomplete\">INCOMPLETE</strong>"},
  }};
  constexpr std::string_view kOpen = "<strong>", kClose = "</strong>";
  const std::string_view text = html;
  std::string out;
  out.reserve(html.size() + html.size() / 8);
  std::size_t at = 0;  // copied up to here
  for (std::size_t open = text.find(kOpen); open != std::string_view::npos;
       open = text.find(kOpen, open + kOpen.size())) {
    const std::string_view rest = text.substr(open + kOpen.size());
    for (const Status& status : kStatuses) {
      if (rest.substr(0, status.name.size()) == status.name &&
          rest.substr(status.name.size(), kClose.size()) == kClose) {
        out.append(text, at, open - at);
        out.append(status.classed);
        at = open + kOpen.size() + status.name.size() + kClose.size();
        break;
      }
    }
  }
  out.append(text, at, std::string_view::npos);
  return out;
}

std::string wrap_tables(const std::string& html) {
  constexpr std::string_view kTable = "<table", kEnd = "</table>";
  std::string out;
  out.reserve(html.size() + 64);
  std::size_t at = 0;
  while (true) {
    const std::size_t open = html.find(kTable, at);
    if (open == std::string::npos) break;
    const std::size_t close = html.find(kEnd, open);
    if (close == std::string::npos) break;
    const std::size_t end = close + kEnd.size();
    out.append(html, at, open - at);
    out += "<div class=\"table-wrap\">";
    out.append(html, open, end - open);
    out += "</div>";
    at = end;
  }
  out.append(html, at, std::string::npos);
  return out;
}

}  // namespace proofline::report
