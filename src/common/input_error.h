#pragma once
// The errors that cross module boundaries, one per cause, each with its exit status
// (README "Exit status"; `proofline man`):
//   bad input or usage     InputError         exit 2 (kExitBadInput)
//   environment or I/O     EnvironmentError   exit 4 (kExitEnvironment)
//   internal bug           anything else      exit 3 (kExitInternal)
//
// An error's message is a complete one-line diagnostic that names where the
// problem is and what was expected, or what the system said, e.g.
//   "claims/x.json:3:14: expected ',' or '}', found 'r'"
//   "claims/x.json: $.rule.confirmed: expected a string, found a number"
//   "CLAIMS.md: cannot write: No space left on device"
// Command-line programs print it as "PROGRAM: MESSAGE" and exit with its status.

#include <stdexcept>
#include <string>

namespace proofline {

/// The user's input is wrong: a file, an argument, a claim, a path that is not there.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// The input was fine but the environment failed: the file system (a full disk, a
/// file too large, a permission, a read-only mount), another OS call, the batch
/// system. Running again after fixing the machine can succeed.
class EnvironmentError : public std::runtime_error {
 public:
  explicit EnvironmentError(const std::string& message) : std::runtime_error(message) {}
};

/// Exit status for bad input or usage, shared by every command (docs/design.md §7).
inline constexpr int kExitBadInput = 2;
/// Exit status for a completed run whose result is negative (tampered ledger, ...).
inline constexpr int kExitNegative = 1;
/// Exit status for an internal error (a bug: please report it).
inline constexpr int kExitInternal = 3;
/// Exit status for a failure of the environment or of I/O (EnvironmentError).
inline constexpr int kExitEnvironment = 4;

/// Throws "MESSAGE: strerror(errnum)" as InputError when `errnum` says a path the
/// user named is not there or is not what it must be (ENOENT, ENOTDIR, EISDIR,
/// ELOOP, ENAMETOOLONG), and as EnvironmentError for every other OS error (ENOSPC,
/// EFBIG, EDQUOT, EIO, EROFS, EACCES, EPERM, EMFILE, ...).
[[noreturn]] void throw_os_error(const std::string& message, int errnum);

}  // namespace proofline
