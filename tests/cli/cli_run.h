#pragma once
// Running the programs from a test: a shell line in a scratch directory, its exit
// status and its output, and small claim files whose agents are shell scripts.

#include <sys/stat.h>

#include <string>

#include "tests/support/scratch_directory.h"
#include "tests/support/shell_command.h"

namespace proofline::cli_test {

using test_support::read_file;
using test_support::ScratchDirectory;
using test_support::write_file;

using Outcome = test_support::ShellOutcome;
using test_support::bin;

/// Runs `line` (a shell command line) in `dir` with PROOFLINE_LEDGER unset.
inline Outcome shell(const ScratchDirectory& dir, const std::string& line) {
  return test_support::run_shell(dir, line);
}

inline Outcome proofline(const ScratchDirectory& dir, const std::string& args) {
  return shell(dir, bin("proofline") + " " + args);
}

/// Runs `update` (one SQL UPDATE of the entries table) on the ledger `db` in `dir` as a
/// co-researcher with write access would: the append-only trigger dropped, the row
/// edited and the trigger put back, so the schema still checks.
inline Outcome edit_ledger_behind_trigger(const ScratchDirectory& dir, const std::string& db,
                                          const std::string& update) {
  return shell(dir, "python3 -c \"import sqlite3; c = sqlite3.connect('" + db +
                        "'); t = c.execute(\\\"SELECT sql FROM sqlite_master WHERE name = "
                        "'entries_no_update'\\\").fetchone()[0]; c.execute('DROP TRIGGER "
                        "entries_no_update'); c.execute(\\\"" +
                        update + "\\\"); c.execute(t); c.commit()\"");
}

/// Writes an executable shell agent that prints a toy result with y = [1, last_y].
inline void write_agent(const ScratchDirectory& dir, const std::string& name, double last_y) {
  write_file(dir.file(name),
             "#!/bin/sh\n"
             "echo '{\"protocol\": 1, \"agent\": {\"name\": \"" +
                 name + "\", \"version\": \"1\"}, \"metrics\": {\"y\": " +
                 "{\"x_name\": \"alpha\", \"x\": [1, 2], \"y\": [1.0, " + std::to_string(last_y) +
                 "]}}, \"checks\": []}'\n");
  ::chmod(dir.file(name).c_str(), 0755);
}

/// Writes ID.json: y must at least double; one rebuild, the agent `agent`.
inline std::string write_claim(const ScratchDirectory& dir, const std::string& id,
                               const std::string& agent, const std::string& extra = "") {
  const std::string path = dir.file(id + ".json");
  write_file(path, "{\"id\": \"" + id + "\", \"title\": \"" + id + "\", \"statement\": \"y at " +
                       "least doubles\", \"metrics\": {\"y\": \"series\"}, \"rule\": {\"let\": " +
                       "{\"gain\": \"last(y) / first(y)\"}, \"confirmed\": \"gain >= 2\", " +
                       "\"broken\": \"gain < 2\"}, \"rebuilds\": [{\"agent\": \"./" + agent +
                       "\"}], \"skeptics\": [], \"quorum\": 1" + extra + "}\n");
  return path;
}

}  // namespace proofline::cli_test
