#pragma once
// The proofline program as a real process: started with posix_spawn, its stdout
// and stderr in files of a scratch directory, $PROOFLINE_LEDGER removed from its
// environment so that only --ledger names the ledger. Tests of concurrent writers
// start several and wait for all.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"

extern char** environ;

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
  std::vector<char*> argv{const_cast<char*>(binary.c_str())};
  for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "PROOFLINE_LEDGER=", 17) != 0) envp.push_back(*e);
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, process.out_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, process.err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (::posix_spawn(&process.pid, binary.c_str(), &actions, nullptr, argv.data(), envp.data()) != 0)
    process.pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return process;
}

inline ProoflineOutcome wait_for_proofline(const ProoflineProcess& process) {
  ProoflineOutcome outcome;
  if (process.pid < 0) return outcome;
  int status = 0;
  ::waitpid(process.pid, &status, 0);
  outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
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
