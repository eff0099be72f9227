#pragma once
// The report's own markup added to the HTML cmark-gfm renders from CLAIMS.md: a class
// on each status written in bold, a scrolling container around each table. Both run
// in one pass, linear in the HTML's length however many statuses or tables it holds
// (the summary of 10^4 claims is one part with a status per row).

#include <string>

namespace proofline::report {

/// Every "<strong>NAME</strong>" with NAME one of CONFIRMED, BROKEN, CONTESTED,
/// INCONCLUSIVE, INCOMPLETE becomes "<strong class=\"status status-name\">NAME</strong>"
/// (name in lower case); the rest is copied unchanged. Claim texts cannot write
/// <strong> (the report escapes them), so every such element is the report's own.
std::string classify_statuses(const std::string& html);

/// Every "<table ...>...</table>" wrapped in <div class="table-wrap">...</div>.
std::string wrap_tables(const std::string& html);

}  // namespace proofline::report
