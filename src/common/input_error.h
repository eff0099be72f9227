#pragma once
// The one error type that crosses module boundaries for bad user input.
//
// An InputError's message is a complete one-line diagnostic that names where the
// problem is and what was expected, e.g.
//   "claims/x.json:3:14: expected ',' or '}', found 'r'"
//   "claims/x.json: $.rule.confirmed: expected a string, found a number"
// Command-line programs print it as "PROGRAM: MESSAGE" and exit with status 2.

#include <stdexcept>
#include <string>

namespace proofline {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// Exit status for bad input or usage, shared by every command (DESIGN §7).
inline constexpr int kExitBadInput = 2;
/// Exit status for a completed run whose result is negative (tampered ledger, ...).
inline constexpr int kExitNegative = 1;

}  // namespace proofline
