#include "src/common/utc_time.h"

#include <cstdint>
#include <cstdio>
#include <ctime>

namespace proofline {

std::string utc_iso8601(std::chrono::system_clock::time_point time, UtcPrecision precision) {
  const std::int64_t micros =
      std::chrono::duration_cast<std::chrono::microseconds>(time.time_since_epoch()).count();
  // Floor division, so an instant before 1970 keeps a fraction in [0, 1) s.
  std::int64_t whole_seconds = micros / 1000000;
  std::int64_t fraction = micros % 1000000;
  if (fraction < 0) {
    fraction += 1000000;
    --whole_seconds;
  }
  const std::time_t seconds = static_cast<std::time_t>(whole_seconds);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[96];
  if (precision == UtcPrecision::kSeconds) {
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  } else {
    std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%06dZ", utc.tm_year + 1900,
                  utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                  static_cast<int>(fraction));
  }
  return text;
}

std::string utc_now_iso8601() { return utc_iso8601(std::chrono::system_clock::now()); }

}  // namespace proofline
