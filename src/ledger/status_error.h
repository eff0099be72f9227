#pragma once
// The one mapping from a failed ledger Status to the error the program ends with
// (README "Exit status"), for code that has a failed Status and no Status to return
// (a command, the run loop, the claim registry's loaders, the report's readers):
// it calls throw_error(status), and run_program (src/cli/command_registry.h) turns
// the proofline::Error into "PROGRAM: MESSAGE" and its exit status.

#include <string>

#include "src/common/error.h"
#include "src/ledger/ledger.h"

namespace proofline::ledger {

/// Throws the proofline::Error whose message is `prefix` followed by
/// status.message(), of the type and exit status of its code:
///   kCorruption (tampering, a damaged file, a bad signature, a refused
///       cosignature): a negative result, Error with exit 1 (kExitNegative);
///   kNotFound, kInvalidArgument, kNotSupported (no ledger there, not a ledger, a
///       schema this build does not read, a wrong argument): bad input, InputError,
///       exit 2;
///   kIoError (a full disk, EIO, a permission, a read-only file or directory, a busy
///       timeout) and kConflict (another writer changed the ledger first; running
///       again decides on what it wrote): the environment, EnvironmentError, exit 4.
/// It throws rather than returns the error so that a catch of InputError or
/// EnvironmentError sees its type. An OK `status` is a bug of the caller: throws
/// std::logic_error (exit 3).
[[noreturn]] void throw_error(const Status& status, const std::string& prefix = "");

/// throw_error(status) unless `status` is OK.
void throw_unless_ok(const Status& status);

}  // namespace proofline::ledger
