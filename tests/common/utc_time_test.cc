#include "src/common/utc_time.h"

#include <gtest/gtest.h>

#include <chrono>
#include <regex>

namespace proofline {
namespace {

using std::chrono::microseconds;
using std::chrono::seconds;
using std::chrono::system_clock;

// 1 700 000 000 s after the epoch is 2023-11-14 22:13:20 UTC: 19 675 whole days
// (1970-01-01 + 19 675 d = 2023-11-14) and 80 000 s = 22 h 13 min 20 s.
const system_clock::time_point kKnownInstant{seconds(1700000000) + microseconds(123456)};

TEST(UtcIso8601, WritesMicrosecondsByDefault) {
  EXPECT_EQ(utc_iso8601(kKnownInstant), "2023-11-14T22:13:20.123456Z");
}

TEST(UtcIso8601, SecondsPrecisionTruncatesTheFraction) {
  const system_clock::time_point almost_next{seconds(1700000000) + microseconds(999999)};
  EXPECT_EQ(utc_iso8601(almost_next, UtcPrecision::kSeconds), "2023-11-14T22:13:20Z");
}

TEST(UtcIso8601, KnowsTheLeapDayOf2000) {
  // 2000-02-29 is day 11 016 after the epoch: 30 years of 365 days plus 7 leap days
  // (1972 ... 1996) is 10 957 days to 2000-01-01, then 31 + 28 more.
  const system_clock::time_point leap_day{seconds(std::int64_t{11016} * 86400)};
  EXPECT_EQ(utc_iso8601(leap_day, UtcPrecision::kSeconds), "2000-02-29T00:00:00Z");
  EXPECT_EQ(utc_iso8601(leap_day), "2000-02-29T00:00:00.000000Z");
}

TEST(UtcIso8601, KeepsAFractionInTheSecondBeforeTheEpoch) {
  const system_clock::time_point before{microseconds(-1)};
  EXPECT_EQ(utc_iso8601(before), "1969-12-31T23:59:59.999999Z");
}

TEST(UtcNowIso8601, LiesBetweenTheClockReadingsAroundIt) {
  const std::string earlier = utc_iso8601(system_clock::now());
  const std::string now = utc_now_iso8601();
  const std::string later = utc_iso8601(system_clock::now());
  EXPECT_TRUE(std::regex_match(now, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{6}Z)")))
      << now;
  // Fixed-width ISO 8601 text orders as the instants do.
  EXPECT_LE(earlier, now);
  EXPECT_LE(now, later);
}

}  // namespace
}  // namespace proofline
