#include "src/orchestrator/process.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/orchestrator/test_support.h"

namespace proofline::orchestrator {
namespace {

using namespace std::chrono_literals;
using testing::process_alive;
using testing::read_file;
using testing::ScratchDirectory;

ProcessSpec shell(const std::string& script, const std::string& directory) {
  ProcessSpec spec;
  spec.executable = "/bin/sh";
  spec.arguments = {"-c", script};
  spec.working_directory = directory;
  return spec;
}

double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

TEST(ProcessTest, ExitCodeAndStdoutAreCaptured) {
  ScratchDirectory dir;
  const ProcessResult result = run_process(shell("printf 'hello'; exit 3", dir.path()));
  EXPECT_EQ(result.termination, Termination::kExited);
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_EQ(result.exit_status(), 3);
  EXPECT_EQ(result.stdout_text, "hello");
}

TEST(ProcessTest, ArgumentsReachTheProgramWithoutAShell) {
  ScratchDirectory dir;
  ProcessSpec spec;
  spec.executable = "/bin/echo";
  spec.arguments = {"$HOME", "a;b", "*"};
  spec.working_directory = dir.path();
  EXPECT_EQ(run_process(spec).stdout_text, "$HOME a;b *\n");
}

TEST(ProcessTest, WorkingDirectoryIsTheGivenDirectory) {
  ScratchDirectory dir;
  const ProcessResult result = run_process(shell("pwd -P", dir.path()));
  EXPECT_EQ(result.stdout_text, std::filesystem::canonical(dir.path()).string() + "\n");
}

TEST(ProcessTest, StandardInputIsEmpty) {
  ScratchDirectory dir;
  ProcessSpec spec;
  spec.executable = "/bin/cat";
  spec.working_directory = dir.path();
  spec.timeout = 5s;
  const ProcessResult result = run_process(spec);
  EXPECT_EQ(result.termination, Termination::kExited);
  EXPECT_EQ(result.stdout_text, "");
}

TEST(ProcessTest, ChildRunsInItsOwnProcessGroup) {
  ScratchDirectory dir;
  const ProcessResult result =
      run_process(shell("cut -d' ' -f5 /proc/$$/stat; echo $$", dir.path()));
  std::istringstream lines(result.stdout_text);
  long pgid = 0, pid = 0;
  lines >> pgid >> pid;
  EXPECT_EQ(pgid, pid);
  EXPECT_NE(pgid, static_cast<long>(::getpgrp()));
}

TEST(ProcessTest, DeathBySignalIsReported) {
  ScratchDirectory dir;
  const ProcessResult result = run_process(shell("kill -SEGV $$", dir.path()));
  EXPECT_EQ(result.termination, Termination::kSignaled);
  EXPECT_EQ(result.signal, SIGSEGV);
  EXPECT_EQ(result.exit_status(), 128 + SIGSEGV);
}

TEST(ProcessTest, TimeoutKillsTheWholeProcessGroup) {
  ScratchDirectory dir;
  ProcessSpec spec = shell("sleep 60 & echo $! > child.pid; wait", dir.path());
  spec.timeout = 300ms;
  spec.kill_grace = 200ms;
  const ProcessResult result = run_process(spec);
  EXPECT_EQ(result.termination, Termination::kTimedOut);
  EXPECT_LT(seconds(result.wall_time), 5.0);
  const pid_t child = std::stoi(read_file(dir.file("child.pid")));
  for (int i = 0; i < 100 && process_alive(child); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(process_alive(child)) << "the agent's child " << child << " survived";
}

TEST(ProcessTest, TimeoutEscalatesToSigkillWhenSigtermIsIgnored) {
  ScratchDirectory dir;
  ProcessSpec spec = shell("trap '' TERM; sleep 60", dir.path());
  spec.timeout = 200ms;
  spec.kill_grace = 200ms;
  const ProcessResult result = run_process(spec);
  EXPECT_EQ(result.termination, Termination::kTimedOut);
  EXPECT_EQ(result.signal, SIGKILL);
  EXPECT_LT(seconds(result.wall_time), 5.0);
}

TEST(ProcessTest, DescendantsAreKilledWhenTheAgentExits) {
  ScratchDirectory dir;
  // The background sleep keeps stdout open: without the group kill the run would
  // last as long as the sleep.
  ProcessSpec spec = shell("sleep 60 & echo $! > child.pid; echo done", dir.path());
  spec.timeout = 30s;
  const ProcessResult result = run_process(spec);
  EXPECT_EQ(result.termination, Termination::kExited);
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.stdout_text, "done\n");
  EXPECT_LT(seconds(result.wall_time), 5.0);
  const pid_t child = std::stoi(read_file(dir.file("child.pid")));
  for (int i = 0; i < 100 && process_alive(child); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(process_alive(child));
}

TEST(ProcessTest, StdoutBeyondTheLimitKillsTheChild) {
  ScratchDirectory dir;
  ProcessSpec spec;
  spec.executable = "/usr/bin/yes";
  spec.working_directory = dir.path();
  spec.stdout_limit = 1000;
  spec.timeout = 30s;
  const ProcessResult result = run_process(spec);
  EXPECT_EQ(result.termination, Termination::kOutputLimit);
  EXPECT_EQ(result.stdout_text.size(), 1000u);
  EXPECT_EQ(result.stdout_text.substr(0, 4), "y\ny\n");
}

TEST(ProcessTest, StderrTailKeepsTheLastBytes) {
  ScratchDirectory dir;
  ProcessSpec spec =
      shell("i=0; while [ $i -lt 3000 ]; do echo line$i >&2; i=$((i+1)); done", dir.path());
  spec.stderr_tail_limit = 64;
  const ProcessResult result = run_process(spec);
  EXPECT_LE(result.stderr_tail.size(), 64u);
  EXPECT_GE(result.stderr_tail.size(), 60u);
  const std::string end = "line2998\nline2999\n";
  ASSERT_GE(result.stderr_tail.size(), end.size());
  EXPECT_EQ(result.stderr_tail.substr(result.stderr_tail.size() - end.size()), end);
}

TEST(ProcessTest, MissingExecutableIsASpawnFailureNotAnException) {
  ScratchDirectory dir;
  ProcessSpec spec;
  spec.executable = dir.file("no-such-agent");
  spec.working_directory = dir.path();
  const ProcessResult result = run_process(spec);
  EXPECT_EQ(result.termination, Termination::kSpawnFailed);
  EXPECT_NE(result.error.find("no-such-agent"), std::string::npos) << result.error;
  EXPECT_NE(result.error.find("No such file"), std::string::npos) << result.error;
}

TEST(ProcessTest, FileWithoutExecutePermissionIsASpawnFailure) {
  ScratchDirectory dir;
  std::ofstream(dir.file("agent.sh")) << "#!/bin/sh\necho hi\n";
  std::filesystem::permissions(dir.file("agent.sh"), std::filesystem::perms::owner_read);
  ProcessSpec spec;
  spec.executable = dir.file("agent.sh");
  spec.working_directory = dir.path();
  const ProcessResult result = run_process(spec);
  EXPECT_EQ(result.termination, Termination::kSpawnFailed);
  EXPECT_NE(result.error.find("Permission denied"), std::string::npos) << result.error;
}

TEST(ProcessTest, ChildrenOfOneSetRunConcurrently) {
  ScratchDirectory dir;
  ProcessSet set;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 4; ++i) set.start(shell("sleep 0.4; echo " + std::to_string(i), dir.path()));
  std::vector<std::string> outputs;
  while (set.size() > 0)
    for (auto& [id, result] : set.wait(10s)) outputs.push_back(result.stdout_text);
  const double elapsed = seconds(std::chrono::steady_clock::now() - start);
  EXPECT_EQ(outputs.size(), 4u);
  EXPECT_LT(elapsed, 1.2) << "four 0.4 s children took " << elapsed << " s: not concurrent";
}

TEST(ProcessTest, ReadableWakeDescriptorEndsTheWait) {
  ScratchDirectory dir;
  ProcessSet set;
  set.start(shell("sleep 5", dir.path()));
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ASSERT_EQ(::write(fds[1], "x", 1), 1);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(set.wait(10s, fds[0]).empty());
  EXPECT_LT(seconds(std::chrono::steady_clock::now() - start), 1.0);
  ::close(fds[0]);
  ::close(fds[1]);
}

TEST(ProcessTest, KillAllCancelsEveryRunningChild) {
  ScratchDirectory dir;
  ProcessSet set;
  set.start(shell("sleep 60", dir.path()));
  set.start(shell("sleep 60", dir.path()));
  const auto results = set.kill_all();
  ASSERT_EQ(results.size(), 2u);
  for (const auto& [id, result] : results) EXPECT_EQ(result.termination, Termination::kCancelled);
  EXPECT_EQ(set.size(), 0u);
}

}  // namespace
}  // namespace proofline::orchestrator
