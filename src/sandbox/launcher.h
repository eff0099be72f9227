#pragma once
// Internal to proofline-confine (launcher_main.cc): one job confined from its launch
// options, as `proofline run` confines it locally (sandbox.h, job_view.h). The fixed
// parts a job's view shares with the others of a batch (the system view for a set
// of protected paths, an agent folder's view) are computed once per launcher.

#include <sys/types.h>

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "src/sandbox/sandbox.h"

namespace CLI {
class App;
}

namespace proofline::sandbox {

/// What a job's launch options say (the launcher's command line before "--").
struct LaunchOptions {
  std::string sha256;  // the agent's planned SHA-256 (hex)
  Limits limits;
  std::vector<std::string> protect;  // never shown to the agent
  std::vector<std::string> inputs;   // declared input files shown read-only
};

/// Adds the launch options to a command line.
void add_launch_options(CLI::App& app, LaunchOptions* options);

/// Parses a launch argv (argv[0], the launcher's path, first): --sha256 HEX
/// [--disk-limit N] [--memory-limit N] [--max-processes N] [--file-size-limit N]
/// [--protect PATH]... [--input PATH]...; false with `error` set (one line).
bool parse_launch_options(const std::vector<std::string>& argv, LaunchOptions* options,
                          std::string* error);

/// One job ready to start: its policy and request, and the buffers they point into
/// (so it stays where prepare() filled it).
struct PreparedJob {
  PreparedJob() = default;
  PreparedJob(const PreparedJob&) = delete;
  PreparedJob& operator=(const PreparedJob&) = delete;
  std::string agent_path;
  std::string agent_bytes;
  std::string model_bytes;
  std::string job_text;
  std::vector<ViewEntry> inputs;
  Policy policy;
  SpawnRequest request;
  LaunchOptions options;
};

class Launcher {
 public:
  /// Jobs' views are mounted on `staging`, an empty directory of ours (kept empty).
  explicit Launcher(std::string staging);

  /// Reads AGENT once (its SHA-256 must be options.sha256) and the job document at
  /// `job_path` with the model it names (whose SHA-256 must be its model_sha256), and
  /// prepares the view: the system part minus the protected paths, the agent's
  /// folder, the inputs, its own job.json and model copy, a work tmpfs. `hidden` are
  /// protected too (the job document's folder, or the whole spool); the computed
  /// parts are shared by the jobs whose protected paths and `hidden` are the same. False with
  /// `error` set (one line) when the agent or model is not what was planned or a file cannot be
  /// read.
  bool prepare(const LaunchOptions& options, const std::string& agent, const std::string& job_path,
               const std::vector<std::string>& hidden, PreparedJob* job, std::string* error) const;

  /// Starts a prepared job confined with these descriptors as its stdin, stdout and
  /// stderr (spawn_confined()); -1 with `error` set when it could not be.
  pid_t start(PreparedJob& job, int in, int out, int err, int* status_fd, std::string* error) const;

 private:
  const std::vector<ViewEntry>& system_view_for(const std::vector<std::string>& protect) const;
  const std::vector<ViewEntry>& folder_view_for(const std::string& agent, bool script,
                                                const std::vector<std::string>& protect) const;

  std::string staging_;
  // Computed once per protected set (every job of a run has the same one).
  mutable std::map<std::vector<std::string>, std::unique_ptr<std::vector<ViewEntry>>> systems_;
  mutable std::map<std::tuple<std::string, bool, std::vector<std::string>>,
                   std::unique_ptr<std::vector<ViewEntry>>>
      folders_;
};

}  // namespace proofline::sandbox
