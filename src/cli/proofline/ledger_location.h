#pragma once
// Which ledger, and which signing key, a command uses. The environment is read once,
// by main(), into a ProgramEnvironment; commands ask ledger_path() and key_path() and
// never read $PROOFLINE_LEDGER or $PROOFLINE_KEY themselves (no library does), so the
// global `--ledger` reaches them as a value, not through setenv.
//
// A command's ledger is, first found:
//   1. the command's own --ledger FILE;
//   2. the global --ledger FILE (`proofline --ledger FILE status`);
//   3. $PROOFLINE_LEDGER, when set and not empty;
//   4. proofline.db in the working directory or the nearest directory above it that
//      holds one, as git finds .git: the search stops after a directory holding .git
//      (the top of a repository) and at a file-system boundary;
//   5. proofline.db in the working directory (a writer creates it there).
// A ledger found above the working directory (4) is named by its absolute path.

#include <string>

namespace proofline::cli {

struct ProgramEnvironment {
  std::string global_ledger;      // the global --ledger, empty when not given
  std::string ledger_variable;    // $PROOFLINE_LEDGER as read at start, empty when unset
  std::string key_variable;       // $PROOFLINE_KEY as read at start, empty when unset
  std::string working_directory;  // absolute
};

/// Reads $PROOFLINE_LEDGER, $PROOFLINE_KEY and the working directory (main(), once).
ProgramEnvironment read_program_environment();

/// The environment commands resolve against; set once by main() before parsing (the
/// global --ledger is filled in by the parse, before any command runs).
ProgramEnvironment& program_environment();

/// How a ledger path was chosen (the numbers above).
enum class LedgerSource { kCommandFlag, kGlobalFlag, kVariable, kFoundAbove, kWorkingDirectory };

struct LedgerLocation {
  std::string path;
  LedgerSource source = LedgerSource::kWorkingDirectory;
};

/// The ledger for a command whose own --ledger is `flag` (empty: not given).
LedgerLocation locate_ledger(const std::string& flag,
                             const ProgramEnvironment& environment = program_environment());

/// locate_ledger(flag).path.
std::string ledger_path(const std::string& flag);

/// The signing key of `ledger_path` for a command whose own --key is `flag`: the flag,
/// else $PROOFLINE_KEY, else LEDGER.key (ledger::key_path_for).
std::string key_path(const std::string& ledger_path, const std::string& flag,
                     const ProgramEnvironment& environment = program_environment());

/// For a writer: one stderr line naming a ledger found above the working directory,
/// so that `register` in a subfolder says which ledger it appends to.
void say_which_ledger(const LedgerLocation& location);

}  // namespace proofline::cli
