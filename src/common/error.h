#pragma once
// The one exception type of the project, and the exit statuses it maps to
// (README "Exit status"; `proofline man`).
//
// Errors travel on two channels:
//   - values: the ledger returns ledger::Status ([[nodiscard]]); code that calls the
//     ledger returns a Status (or a value carrying one) where it can; a command
//     returns its exit status as an int (src/cli/command_registry.h, set_run);
//   - proofline::Error, thrown for an expected failure where there is no value to
//     return it in: bad input found deep in a parser, an OS call that failed, a
//     ledger Status in code that has no Status to return (ledger::error_of() in
//     src/ledger/status_error.h builds it, the one mapping from a Status to an exit).
// The program's edge (run_program) catches proofline::Error once, prints its
// message as "PROGRAM: MESSAGE" and exits with exit_status(). Any other exception
// reaching it is a bug: "PROGRAM: internal error: ...", exit 3. No other exception
// type crosses a library boundary for an expected failure.
//
// An error's message is a complete one-line diagnostic that names where the
// problem is and what was expected, or what the system said, e.g.
//   "claims/x.json:3:14: expected ',' or '}', found 'r'"
//   "claims/x.json: $.rule.confirmed: expected a string, found a number"
//   "CLAIMS.md: cannot write: No space left on device"

#include <stdexcept>
#include <string>

namespace proofline {

/// Exit status for a completed command whose result is negative (a tampered
/// ledger, a claim in a --fail-on state, no IK solution, ...).
inline constexpr int kExitNegative = 1;
/// Exit status for bad input or usage, shared by every command (docs/design.md §7).
inline constexpr int kExitBadInput = 2;
/// Exit status for an internal error (a bug: please report it).
inline constexpr int kExitInternal = 3;
/// Exit status for a failure of the environment or of I/O (EnvironmentError).
inline constexpr int kExitEnvironment = 4;

/// An expected failure: what() is its complete one-line message, exit_status() the
/// status the program ends with (kExitNegative, kExitBadInput or kExitEnvironment).
class Error : public std::runtime_error {
 public:
  Error(int exit_status, const std::string& message)
      : std::runtime_error(message), exit_status_(exit_status) {}
  int exit_status() const { return exit_status_; }

 private:
  int exit_status_;
};

/// The user's input is wrong: a file, an argument, a claim, a path that is not
/// there. Exit 2.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(kExitBadInput, message) {}
};

/// The input was fine but the environment failed: the file system (a full disk, a
/// file too large, a permission, a read-only mount), another OS call, the batch
/// system. Running again after fixing the machine can succeed. Exit 4.
class EnvironmentError : public Error {
 public:
  explicit EnvironmentError(const std::string& message) : Error(kExitEnvironment, message) {}
};

/// Throws "MESSAGE: strerror(errnum)" as InputError when `errnum` says a path the
/// user named is not there or is not what it must be (ENOENT, ENOTDIR, EISDIR,
/// ELOOP, ENAMETOOLONG), and as EnvironmentError for every other OS error (ENOSPC,
/// EFBIG, EDQUOT, EIO, EROFS, EACCES, EPERM, EMFILE, ...).
[[noreturn]] void throw_os_error(const std::string& message, int errnum);

}  // namespace proofline
