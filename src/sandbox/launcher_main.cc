// proofline-confine: runs one agent confined exactly as `proofline run` does locally
// (sandbox.h, job_view.h), for a batch job on a compute node (the Slurm executor's
// batch script runs it; README "Running on a cluster").
//
//   proofline-confine --sha256 HEX [--disk-limit N] [--memory-limit N]
//       [--max-processes N] [--file-size-limit N] [--protect PATH]... [--input PATH]...
//       [--record FILE] -- AGENT --job JOB.json
//
// It reads AGENT once and runs the bytes it read (their SHA-256 must be HEX), reads
// JOB.json and the model it names (whose SHA-256 must be the document's
// model_sha256), and shows the agent its folder, the inputs and the system part of a
// view minus the protected paths, its own job.json and model copy, and a work tmpfs
// of --disk-limit bytes. Its stdin, stdout and stderr are the agent's. It exits with
// the agent's status (128 + N for signal N); SIGTERM, SIGINT and SIGHUP are passed to
// the agent, and if this process dies the agent dies with it. --record FILE receives
// the confinement that ran (sandbox::describe()) before the agent starts.
// Exit 125 with one line on stderr: the agent or the model is not what was planned,
// the job document is unreadable, the agent filled its work directory, or it could
// not be confined.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "src/common/sha256.h"
#include "src/sandbox/job_view.h"
#include "src/sandbox/sandbox.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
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

// The whole file, from a regular file opened without blocking (a FIFO is refused).
std::string read_regular_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail(path + ": cannot open: " + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    fail(path + ": expected a regular file");
  }
  std::string bytes;
  char buffer[1 << 16];
  ssize_t n;
  while ((n = ::read(fd, buffer, sizeof buffer)) > 0) bytes.append(buffer, n);
  const int error = errno;
  ::close(fd);
  if (n < 0) fail(path + ": cannot read: " + std::strerror(error));
  return bytes;
}

std::string make_staging() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/proofline-confine-XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr)
    fail(pattern + ": cannot create the view's mount point: " + std::strerror(errno));
  return pattern;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs one agent confined, as proofline run does (for batch jobs)"};
  std::string sha256, record;
  Limits limits;
  std::vector<std::string> protect, inputs, command;
  app.add_option("--sha256", sha256, "The agent's planned SHA-256 (hex)")->required();
  app.add_option("--disk-limit", limits.disk_bytes, "Bytes of the work tmpfs");
  app.add_option("--memory-limit", limits.address_space_bytes, "RLIMIT_AS bytes; 0 = none");
  app.add_option("--max-processes", limits.max_processes, "RLIMIT_NPROC; 0 = none");
  app.add_option("--file-size-limit", limits.file_size_bytes, "RLIMIT_FSIZE bytes; 0 = none");
  app.add_option("--protect", protect, "A path never shown to the agent");
  app.add_option("--input", inputs, "A declared input file shown read-only");
  app.add_option("--record", record, "Where the confinement that ran is written (JSON)");
  app.add_option("command", command, "AGENT --job JOB.json")->required();
  app.positionals_at_end();
  CLI11_PARSE(app, argc, argv);
  if (command.size() != 3 || command[1] != "--job")
    fail("expected AGENT --job JOB.json after the options");
  const std::string agent_path = fs::absolute(command[0]).lexically_normal().string();
  const std::string job_path = command[2];

  const proofline::sandbox::Support& support = proofline::sandbox::probe();
  if (!support.usable())
    fail("cannot confine the agent on " + fs::path("/").string() + ": " + support.problem);
  const std::string agent_bytes = read_regular_file(agent_path);
  const std::string agent_sha256 = proofline::sha256_hex(agent_bytes);
  if (agent_sha256 != sha256)
    fail("the agent " + agent_path + " changed since planning (planned " + sha256.substr(0, 12) +
         ", found " + agent_sha256.substr(0, 12) + ")");
  json document;
  try {
    document = json::parse(read_regular_file(job_path));
  } catch (const json::exception& error) {
    fail(job_path + ": expected a job document: " + error.what());
  }
  // A claim with no study has no robot: its job names no model, and none is shown.
  const std::string model_path = document.value("model_path", "");
  const bool has_model = !model_path.empty();
  const std::string model_bytes = has_model ? read_regular_file(model_path) : std::string();
  if (has_model && proofline::sha256_hex(model_bytes) != document.value("model_sha256", ""))
    fail("the model " + model_path + " changed since planning");

  const std::string staging = make_staging();
  protect.push_back(staging);
  protect.push_back(fs::absolute(job_path).parent_path().string());
  const std::vector<proofline::sandbox::ViewEntry> system =
      proofline::sandbox::system_view(protect);
  const std::vector<proofline::sandbox::ViewEntry> folder = proofline::sandbox::agent_folder_view(
      agent_path, proofline::sandbox::is_script(agent_bytes), protect);
  proofline::sandbox::JobView view;
  view.job_directory = staging + "/job";
  view.agent_path = agent_path;
  view.agent_bytes = &agent_bytes;
  view.agent_folder = &folder;
  view.fixed = &system;
  view.inputs = proofline::sandbox::view_of(inputs, protect);
  const std::string model_name = fs::path(model_path).filename().string();
  const std::string model_copy = has_model ? view.job_directory + "/" + model_name : "";
  document["model_path"] = model_copy;
  if (has_model && document.contains("params") && document["params"].is_object() &&
      document["params"].value("model", "") == model_path)
    document["params"]["model"] = model_copy;
  const std::string job_text = document.dump(2) + "\n";
  view.files = {{"job.json", &job_text}};
  if (has_model) view.files.push_back({model_name, &model_bytes});

  proofline::sandbox::Policy policy;
  policy.staging = staging;
  policy.fixed = &system;
  policy.entries = proofline::sandbox::job_entries(view);
  policy.work = proofline::sandbox::work_of(view);
  policy.limits = limits;
  policy.die_with_parent = true;
  if (!record.empty()) {
    std::ofstream out(record, std::ios::trunc);
    out << proofline::sandbox::describe(support, limits).dump() << "\n";
    if (!out) fail(record + ": cannot write");
  }

  struct sigaction action {};
  action.sa_handler = forward;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) ::sigaction(sig, &action, nullptr);
  proofline::sandbox::SpawnRequest request;
  request.executable = agent_path;
  request.exec_file = proofline::sandbox::exec_file_of(view);
  request.argv = {agent_path, "--job", view.job_directory + "/job.json"};
  request.environment = proofline::sandbox::allowlisted_environment(policy.work);
  request.stdin_fd = 0;
  request.stdout_fd = 1;
  request.stderr_fd = 2;
  request.policy = &policy;
  std::string error;
  int status_fd = -1;
  const pid_t reaper = proofline::sandbox::spawn_confined(request, &status_fd, &error);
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
  if (known && exit.disk_full)
    fail("the agent filled its work directory (--disk-limit " +
         std::to_string(limits.disk_bytes == 0 ? Limits::kDefaultDiskBytes : limits.disk_bytes) +
         " bytes)");
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : kLauncherFailed;
}
