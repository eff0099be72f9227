#pragma once
// The proofline program as a real process: started with posix_spawn
// (tests/support/spawn.h), its stdout
// and stderr in files of a scratch directory, $PROOFLINE_LEDGER removed from its
// environment so that only --ledger names the ledger. Tests of concurrent writers
// start several and wait for all.

#include <string>
#include <vector>

#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"
#include "tests/support/spawn.h"

namespace proofline::test_support {

struct ProoflineProcess {
  pid_t pid = -1;
  std::string out_file;
  std::string err_file;
};

struct ProoflineOutcome {
  int status = -1;  // exit code, or 128 + signal
  std::string out;
  std::string err;
};

inline ProoflineProcess start_proofline(const std::vector<std::string>& args,
                                        const ScratchDirectory& scratch) {
  static int serial = 0;
  ProoflineProcess process;
  ++serial;
  process.out_file = scratch.file("proofline-out." + std::to_string(serial));
  process.err_file = scratch.file("proofline-err." + std::to_string(serial));
  const std::string binary = std::string(proofline::test_paths::bin_dir()) + "/proofline";
  const std::vector<std::string> environment = environment_without({"PROOFLINE_LEDGER"});
  process.pid = spawn_program(binary, args, {"", process.out_file, process.err_file}, &environment);
  return process;
}

inline ProoflineOutcome wait_for_proofline(const ProoflineProcess& process) {
  ProoflineOutcome outcome;
  if (process.pid < 0) return outcome;
  outcome.status = exit_code(wait_for_status(process.pid));
  outcome.out = read_file(process.out_file);
  outcome.err = read_file(process.err_file);
  return outcome;
}

inline ProoflineOutcome run_proofline(const std::vector<std::string>& args,
                                      const ScratchDirectory& scratch) {
  return wait_for_proofline(start_proofline(args, scratch));
}

/// Starts every command at once, then waits for all: the outcomes in the same order.
inline std::vector<ProoflineOutcome> run_concurrently(
    const std::vector<std::vector<std::string>>& commands, const ScratchDirectory& scratch) {
  std::vector<ProoflineProcess> processes;
  for (const auto& args : commands) processes.push_back(start_proofline(args, scratch));
  std::vector<ProoflineOutcome> outcomes;
  for (const ProoflineProcess& process : processes) outcomes.push_back(wait_for_proofline(process));
  return outcomes;
}

}  // namespace proofline::test_support
