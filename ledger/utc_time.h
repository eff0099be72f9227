#pragma once
// Wall-clock time as the ledger records it.

#include <string>

namespace proofline::ledger {

/// Now, in UTC, ISO 8601 with microseconds: "2026-12-13T11:21:28.123456Z".
std::string utc_now_iso8601();

}  // namespace proofline::ledger
