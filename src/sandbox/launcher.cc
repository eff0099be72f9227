#include "src/sandbox/launcher.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "src/common/sha256.h"
#include "src/sandbox/job_view.h"

namespace proofline::sandbox {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The whole file, from a regular file opened without blocking (a FIFO is refused).
bool read_regular_file(const std::string& path, std::string* bytes, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    *error = path + ": expected a regular file";
    return false;
  }
  bytes->clear();
  char buffer[1 << 16];
  ssize_t n;
  while ((n = ::read(fd, buffer, sizeof buffer)) > 0) bytes->append(buffer, n);
  const int read_error = errno;
  ::close(fd);
  if (n < 0) {
    *error = path + ": cannot read: " + std::strerror(read_error);
    return false;
  }
  return true;
}

}  // namespace

void add_launch_options(CLI::App& app, LaunchOptions* options) {
  app.add_option("--sha256", options->sha256, "The agent's planned SHA-256 (hex)")->required();
  app.add_option("--disk-limit", options->limits.disk_bytes, "Bytes of the work tmpfs");
  app.add_option("--memory-limit", options->limits.address_space_bytes,
                 "RLIMIT_AS bytes per process; 0 = none");
  app.add_option("--max-processes", options->limits.max_processes, "RLIMIT_NPROC; 0 = none");
  app.add_option("--file-size-limit", options->limits.file_size_bytes,
                 "RLIMIT_FSIZE bytes; 0 = none");
  app.add_option("--protect", options->protect, "A path never shown to the agent");
  app.add_option("--input", options->inputs, "A declared input file shown read-only");
}

bool parse_launch_options(const std::vector<std::string>& argv, LaunchOptions* options,
                          std::string* error) {
  CLI::App app{"launch options"};
  add_launch_options(app, options);
  // CLI11 takes the arguments last first, without argv[0].
  std::vector<std::string> reversed(argv.rbegin(), argv.rend());
  if (!reversed.empty()) reversed.pop_back();
  try {
    app.parse(reversed);
  } catch (const CLI::Error& failure) {
    *error = std::string("expected the launcher's options: ") + failure.what();
    return false;
  }
  return true;
}

Launcher::Launcher(std::string staging) : staging_(std::move(staging)) {}

const std::vector<ViewEntry>& Launcher::system_view_for(
    const std::vector<std::string>& protect) const {
  auto& slot = systems_[protect];
  if (!slot) slot = std::make_unique<std::vector<ViewEntry>>(system_view(protect));
  return *slot;
}

const std::vector<ViewEntry>& Launcher::folder_view_for(
    const std::string& agent, bool script, const std::vector<std::string>& protect) const {
  auto& slot = folders_[{agent, script, protect}];
  if (!slot)
    slot = std::make_unique<std::vector<ViewEntry>>(agent_folder_view(agent, script, protect));
  return *slot;
}

bool Launcher::prepare(const LaunchOptions& options, const std::string& agent,
                       const std::string& job_path, const std::vector<std::string>& hidden,
                       PreparedJob* job, std::string* error) const {
  job->options = options;
  job->agent_path = fs::absolute(agent).lexically_normal().string();
  if (!read_regular_file(job->agent_path, &job->agent_bytes, error)) return false;
  const std::string agent_sha256 = sha256_hex(job->agent_bytes);
  if (agent_sha256 != options.sha256) {
    *error = "the agent " + job->agent_path + " changed since planning (planned " +
             options.sha256.substr(0, 12) + ", found " + agent_sha256.substr(0, 12) + ")";
    return false;
  }
  std::string text;
  if (!read_regular_file(job_path, &text, error)) return false;
  json document;
  try {
    document = json::parse(text);
  } catch (const json::exception& failure) {
    *error = job_path + ": expected a job document: " + failure.what();
    return false;
  }
  if (!document.is_object()) {
    *error = job_path + ": expected a job document (a JSON object)";
    return false;
  }
  const std::string model_path =
      document.contains("model_path") && document["model_path"].is_string()
          ? document["model_path"].get<std::string>()
          : std::string();
  if (!model_path.empty()) {
    if (!read_regular_file(model_path, &job->model_bytes, error)) return false;
    const json planned = document.value("model_sha256", json(""));
    if (!planned.is_string() || sha256_hex(job->model_bytes) != planned.get<std::string>()) {
      *error = "the model " + model_path + " changed since planning";
      return false;
    }
  }

  std::vector<std::string> protect = options.protect;
  protect.push_back(staging_);
  protect.insert(protect.end(), hidden.begin(), hidden.end());
  const std::vector<ViewEntry>& system = system_view_for(protect);
  const bool script = is_script(job->agent_bytes);
  JobView view;
  view.job_directory = staging_ + "/job";
  view.agent_path = job->agent_path;
  view.agent_bytes = &job->agent_bytes;
  view.agent_folder = &folder_view_for(job->agent_path, script, protect);
  view.fixed = &system;
  job->inputs = view_of(options.inputs, protect);
  view.inputs = job->inputs;
  const std::string model_name = point_at_model_copy(view.job_directory, &document);
  job->job_text = document.dump(2) + "\n";
  view.files = {{"job.json", &job->job_text}};
  if (!model_name.empty()) view.files.push_back({model_name, &job->model_bytes});

  job->policy.staging = staging_;
  job->policy.fixed = &system;
  job->policy.entries = job_entries(view);
  job->policy.work = work_of(view);
  job->policy.limits = options.limits;
  job->policy.die_with_parent = true;
  job->request.executable = job->agent_path;
  job->request.exec_file = exec_file_of(view);
  job->request.argv = {job->agent_path, "--job", view.job_directory + "/job.json"};
  job->request.environment = allowlisted_environment(job->policy.work);
  job->request.policy = &job->policy;
  return true;
}

pid_t Launcher::start(PreparedJob& job, int in, int out, int err, int* status_fd,
                      std::string* error) const {
  job.request.stdin_fd = in;
  job.request.stdout_fd = out;
  job.request.stderr_fd = err;
  return spawn_confined(job.request, status_fd, error);
}

}  // namespace proofline::sandbox
