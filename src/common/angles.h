#pragma once
// The angle constants every module shares: π and the degree, in radians.
//
// They are the C library's M_PI (POSIX <cmath>), named once here so that no file
// spells π's digits again.

#include <cmath>

namespace proofline {

/// π (rad).
inline constexpr double kPi = M_PI;
/// One degree (rad): π / 180.
inline constexpr double kDegree = M_PI / 180.0;

}  // namespace proofline
