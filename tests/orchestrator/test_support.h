#pragma once
// Helpers shared by the orchestrator tests: scratch directories and process liveness.

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"

namespace proofline::orchestrator::testing {

using test_support::read_file;
using test_support::ScratchDirectory;

/// Whether `pid` still runs: absent from /proc or a zombie (dead, waiting for a
/// parent that may never reap it in a container) both count as gone.
inline bool process_alive(pid_t pid) {
  if (::kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  if (close == std::string::npos || close + 2 >= line.size()) return false;
  return line[close + 2] != 'Z' && line[close + 2] != 'X';
}

/// The directory of the test agents (shell scripts that speak protocol v1).
inline std::string agent(const std::string& name) {
  return std::string(proofline::test_paths::source_dir()) + "/tests/orchestrator/agents/" + name;
}

}  // namespace proofline::orchestrator::testing
