#pragma once
// A program started as a real process with posix_spawn (no shell), its standard
// streams redirected to files: the one way the tests start the built programs and
// agents (tests/support/proofline_process.h, tests/agents/agent_runner.cc, the demo
// and end-to-end tests).

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

extern char** environ;

namespace proofline::test_support {

/// Where the child's streams go: a file path each, truncated and created 0644 for
/// the outputs; empty leaves the stream as the test's own.
struct SpawnFiles {
  std::string in;
  std::string out;
  std::string err;
};

/// This process's environment without the variables named in `drop`, then `extra`
/// ("NAME=value" each), for spawn_program's `environment`.
inline std::vector<std::string> environment_without(const std::vector<std::string>& drop,
                                                    const std::vector<std::string>& extra = {}) {
  std::vector<std::string> environment(extra);
  for (char** entry = environ; *entry; ++entry) {
    bool dropped = false;
    for (const std::string& name : drop)
      dropped = dropped || std::strncmp(*entry, (name + "=").c_str(), name.size() + 1) == 0;
    if (!dropped) environment.push_back(*entry);
  }
  return environment;
}

/// Starts `program` with argv = {program, args...} and `environment` (this process's
/// own when null). Returns its pid, or -1 when posix_spawn refused.
inline pid_t spawn_program(const std::string& program, const std::vector<std::string>& args,
                           const SpawnFiles& files,
                           const std::vector<std::string>* environment = nullptr) {
  std::vector<char*> argv{const_cast<char*>(program.c_str())};
  for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  std::vector<char*> envp;
  if (environment) {
    for (const std::string& entry : *environment) envp.push_back(const_cast<char*>(entry.c_str()));
    envp.push_back(nullptr);
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!files.in.empty())
    posix_spawn_file_actions_addopen(&actions, 0, files.in.c_str(), O_RDONLY, 0);
  if (!files.out.empty())
    posix_spawn_file_actions_addopen(&actions, 1, files.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
  if (!files.err.empty())
    posix_spawn_file_actions_addopen(&actions, 2, files.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
  pid_t pid = -1;
  if (::posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(),
                    environment ? envp.data() : environ) != 0)
    pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

/// Waits for `pid`: waitpid's raw status (decode with WIFEXITED and friends).
inline int wait_for_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

/// A raw wait status as one number: the exit code, or 128 + the signal.
inline int exit_code(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace proofline::test_support
