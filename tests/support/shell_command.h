#pragma once
// A shell line run from a test in a scratch directory, as a user types it: its exit
// status and what it printed on stdout and stderr (through files in the directory).
// $PROOFLINE_LEDGER is unset first, so only the line itself names a ledger. The
// caller quotes the arguments. Shared by the CLI tests (tests/cli) and the ledger's
// command-line tests (tests/ledger).

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"

namespace proofline::test_support {

struct ShellOutcome {
  int status = -1;  // the exit status, or -1 when the shell did not exit normally
  std::string out;
  std::string err;
};

inline ShellOutcome run_shell(const ScratchDirectory& dir, const std::string& line) {
  const std::string out = dir.file(".stdout");
  const std::string err = dir.file(".stderr");
  const std::string command = "cd '" + dir.path() + "' && unset PROOFLINE_LEDGER && " + line +
                              " >'" + out + "' 2>'" + err + "'";
  const int raw = std::system(command.c_str());
  ShellOutcome run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = read_file(out);
  run.err = read_file(err);
  return run;
}

/// The built `program` (test_paths::bin_dir()/program), quoted for a shell line.
inline std::string bin(const std::string& program) {
  return "'" + proofline::test_paths::bin_dir() + "/" + program + "'";
}

}  // namespace proofline::test_support
