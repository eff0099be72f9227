#pragma once
// Zero without a sign for the ffsm commands' text and CSV output: det J at a
// singular configuration is −0.0 as often as 0.0, and a reader (or a diff) must not
// see "-0". JSON output goes through cli::json_text, which does the same for every
// number of a document.

namespace proofline::cli {

/// `value`, with −0.0 replaced by +0.0 (every other value, NaN included, unchanged).
inline double unsigned_zero(double value) { return value == 0.0 ? 0.0 : value; }

}  // namespace proofline::cli
