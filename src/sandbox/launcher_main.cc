// proofline-confine: runs agents confined exactly as `proofline run` does locally
// (sandbox.h, job_view.h), for batch jobs on a compute node (the Slurm executor's
// batch script runs it; README "Running on a cluster").
//
//   proofline-confine --sha256 HEX [--disk-limit N] [--memory-limit N]
//       [--max-processes N] [--file-size-limit N] [--protect PATH]... [--input PATH]...
//       [--record FILE] -- AGENT --job JOB.json
//   proofline-confine --batch SPOOL MANIFEST FIRST LAST TIMEOUT_MS KILL_GRACE_MS
//
// The first form reads AGENT once and runs the bytes it read (their SHA-256 must be
// HEX), reads JOB.json and the model it names (whose SHA-256 must be the document's
// model_sha256), and shows the agent its folder, the inputs and the system part of a
// view minus the protected paths, its own job.json and model copy, and a work tmpfs
// of --disk-limit bytes. Its stdin, stdout and stderr are the agent's. It exits with
// the agent's status (128 + N for signal N); SIGTERM, SIGINT and SIGHUP are passed to
// the agent, and if this process dies the agent dies with it. --record FILE receives
// the confinement that ran (sandbox::describe()) before the agent starts.
// Exit 125 with one line on stderr: the agent or the model is not what was planned,
// the job document is unreadable, the agent filled its work directory, or it could
// not be confined.
//
// The second form is one Slurm array task (batch_task.h): the jobs on lines
// FIRST..LAST of MANIFEST, each with the options of SPOOL/jobs/KEY/launch, each
// confined and committed to the spool on its own, under a time limit of its own.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "src/sandbox/batch_task.h"
#include "src/sandbox/launcher.h"
#include "src/sandbox/sandbox.h"

namespace {

namespace fs = std::filesystem;
using proofline::sandbox::Limits;

constexpr int kLauncherFailed = 125;

volatile sig_atomic_t g_agent_group = 0;

void forward(int sig) {
  if (g_agent_group > 0) ::kill(-g_agent_group, sig);
}

[[noreturn]] void fail(const std::string& message) {
  std::cerr << "proofline-confine: " << message << "\n";
  std::exit(kLauncherFailed);
}

std::string make_staging() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/proofline-confine-XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr)
    fail(pattern + ": cannot create the view's mount point: " + std::strerror(errno));
  return pattern;
}

int run_batch(int argc, char** argv) {
  auto number = [&](int i) -> long long {
    char* end = nullptr;
    const long long value = std::strtoll(argv[i], &end, 10);
    if (end == argv[i] || *end != 0 || value < 0) {
      std::cerr << "proofline-confine: --batch: argument " << i - 1
                << ": expected a non-negative integer, found '" << argv[i] << "'\n";
      std::exit(2);
    }
    return value;
  };
  if (argc != 8) {
    std::cerr << "proofline-confine: --batch: expected SPOOL MANIFEST FIRST LAST TIMEOUT_MS "
                 "KILL_GRACE_MS\n";
    return 2;
  }
  proofline::sandbox::BatchTask task;
  task.spool = fs::absolute(argv[2]).lexically_normal().string();
  task.manifest = argv[3];
  task.first = static_cast<std::size_t>(number(4));
  task.last = static_cast<std::size_t>(number(5));
  task.timeout_ms = number(6);
  task.kill_grace_ms = number(7);
  return proofline::sandbox::run_batch_task(task);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--batch") == 0) return run_batch(argc, argv);
  CLI::App app{"Runs one agent confined, as proofline run does (for batch jobs)"};
  proofline::sandbox::LaunchOptions options;
  std::string record;
  std::vector<std::string> command;
  proofline::sandbox::add_launch_options(app, &options);
  app.add_option("--record", record, "Where the confinement that ran is written (JSON)");
  app.add_option("command", command, "AGENT --job JOB.json")->required();
  app.positionals_at_end();
  CLI11_PARSE(app, argc, argv);
  if (command.size() != 3 || command[1] != "--job")
    fail("expected AGENT --job JOB.json after the options");
  const std::string job_path = command[2];

  const proofline::sandbox::Support& support = proofline::sandbox::probe();
  if (!support.usable()) fail("cannot confine the agent: " + support.problem);
  const std::string staging = make_staging();
  const proofline::sandbox::Launcher launcher(staging);
  proofline::sandbox::PreparedJob job;
  std::string error;
  if (!launcher.prepare(options, command[0], job_path,
                        {fs::absolute(job_path).parent_path().string()}, &job, &error)) {
    ::rmdir(staging.c_str());
    fail(error);
  }
  if (!record.empty()) {
    std::ofstream out(record, std::ios::trunc);
    out << proofline::sandbox::describe(support, options.limits).dump() << "\n";
    if (!out) fail(record + ": cannot write");
  }

  struct sigaction action {};
  action.sa_handler = forward;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) ::sigaction(sig, &action, nullptr);
  int status_fd = -1;
  const pid_t reaper = launcher.start(job, 0, 1, 2, &status_fd, &error);
  if (reaper < 0) {
    ::rmdir(staging.c_str());
    fail(error);
  }
  g_agent_group = reaper;
  int status = 0;
  while (::waitpid(reaper, &status, 0) < 0 && errno == EINTR) {
  }
  proofline::sandbox::AgentExit exit;
  const bool known = proofline::sandbox::read_agent_status(status_fd, &exit);
  ::close(status_fd);
  ::rmdir(staging.c_str());
  if (known) status = exit.wait_status;
  const Limits& limits = options.limits;
  if (known && exit.disk_full)
    fail("the agent filled its work directory (--disk-limit " +
         std::to_string(limits.disk_bytes == 0 ? Limits::kDefaultDiskBytes : limits.disk_bytes) +
         " bytes)");
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : kLauncherFailed;
}
