#pragma once
// Wall-clock time as the ledger records it: src/common/utc_time.h's formatter, with
// microseconds ("2026-12-13T11:21:28.123456Z").

#include "src/common/utc_time.h"

namespace proofline::ledger {

using proofline::utc_now_iso8601;

}  // namespace proofline::ledger
