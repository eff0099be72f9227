#pragma once
// Wall-clock instants as ISO 8601 text in UTC: the one formatter of the ledger's
// entry times, the verdicts' start and end times and the report's "generated" line.

#include <chrono>
#include <string>

namespace proofline {

/// How many digits of the second's fraction an ISO 8601 time carries.
enum class UtcPrecision {
  kSeconds,       // "2026-12-13T11:21:28Z"
  kMicroseconds,  // "2026-12-13T11:21:28.123456Z"
};

/// `time` in UTC, ISO 8601, truncated (never rounded) to `precision`.
std::string utc_iso8601(std::chrono::system_clock::time_point time,
                        UtcPrecision precision = UtcPrecision::kMicroseconds);

/// Now, in UTC, ISO 8601 with microseconds: "2026-12-13T11:21:28.123456Z".
std::string utc_now_iso8601();

}  // namespace proofline
