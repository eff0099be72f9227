#include "src/orchestrator/local_executor.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "src/common/input_error.h"
#include "src/common/sha256.h"

namespace proofline::orchestrator {

// The vocabulary of claims/ (claims, jobs, verdict records).
using claims::Job;
using claims::job_document;
namespace {

namespace fs = std::filesystem;

std::string directory_safe(const std::string& text) {
  std::string out;
  for (char c : text) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? c : '_';
  return out;
}

// Files in the run directory are scratch inputs of this run only: a crash makes the
// run itself void, so they need no fsync (write_file_atomically's would cost a disk
// flush per job; the one flush per job that matters is the ledger's).
void write_scratch_file(const std::string& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << contents;
  out.close();
  if (!out) throw_os_error(path + ": cannot write", errno);
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open()) throw_os_error(path + ": cannot open", errno);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw_os_error(path + ": cannot read", errno);
  return bytes;
}

}  // namespace

// Agent binaries hashed at launch, each once while its inode, size and change time
// stay the same (the change time cannot be set back by a user).
class LocalExecutor::LaunchHashes {
 public:
  std::string agent_sha256(const std::string& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) return "";
    Key key{path,         info.st_dev,         info.st_ino,
            info.st_size, info.st_ctim.tv_sec, info.st_ctim.tv_nsec};
    auto found = cache_.find(key);
    if (found != cache_.end()) return found->second;
    std::string hash;
    try {
      hash = sha256_file_hex(path);
    } catch (const std::exception&) {
      return "";
    }
    cache_.emplace(key, hash);
    return hash;
  }

 private:
  using Key = std::tuple<std::string, dev_t, ino_t, off_t, time_t, long>;
  std::map<Key, std::string> cache_;
};

LocalExecutor::LocalExecutor(const RunOptions& options, std::string run_directory)
    : options_(options),
      run_directory_(std::move(run_directory)),
      workers_(options.jobs > 0 ? static_cast<std::size_t>(options.jobs)
                                : std::max(1u, std::thread::hardware_concurrency())),
      launch_hashes_(std::make_unique<LaunchHashes>()) {
  if (!options.confine) return;
  // Every job's policy shares the read grants, computed and opened once.
  const sandbox::Support& support = sandbox::probe();
  if (!support.usable())
    throw EnvironmentError("run: cannot confine the agents: " + support.problem +
                           " (--unconfined runs them without confinement)");
  std::vector<std::string> protect = options.protected_paths;
  protect.push_back(run_directory_);
  for (const std::string& path : sandbox::always_protected()) protect.push_back(path);
  base_policy_.readable = sandbox::readable_roots(protect);
  opened_grants_ = std::make_unique<sandbox::OpenedGrants>(base_policy_.readable);
  base_policy_.readable_opened = opened_grants_.get();
  base_policy_.limits = options.limits;
  confinement_ = sandbox::describe(support, options.limits);
}

LocalExecutor::~LocalExecutor() = default;

// The job's private directory: its own job.json and model copy, read-only to the
// agent, and work/ (cwd, HOME, TMPDIR), the only place it may write.
void LocalExecutor::start(const ExecutorJob& given) {
  const Job& job = *given.job;
  AgentOutcome outcome;
  outcome.ticket = given.ticket;
  outcome.confinement = confinement_;
  const fs::path directory =
      fs::path(run_directory_) / (std::to_string(++serial_) + "-" + directory_safe(job.claim_id) +
                                  "-" + job.roster_label() + "-" + job.inputs_key.substr(0, 12));
  std::error_code error;
  fs::create_directory(directory, error);
  if (!error) fs::create_directory(directory / "work", error);
  if (error)
    throw_os_error(directory.string() + ": cannot create the job directory", error.value());
  auto refuse = [&](const std::string& why) {
    outcome.error = why;
    refused_.push_back(std::move(outcome));
  };

  std::string model_bytes;
  const bool has_model = !job.model_path.empty();  // a claim with no study has no robot
  try {
    if (has_model) model_bytes = read_whole_file(job.model_path);
  } catch (const std::runtime_error& failure) {
    // Gone (InputError) or unreadable (EnvironmentError): this job's ERROR alone.
    return refuse(std::string("the model is gone since planning: ") + failure.what());
  }
  const std::string model_sha256 = has_model ? sha256_hex(model_bytes) : std::string();
  if (model_sha256 != job.model_sha256) {
    return refuse("the model " + job.model_path + " changed since planning (planned " +
                  job.model_sha256.substr(0, 12) + ", found " + model_sha256.substr(0, 12) +
                  "); run again to plan with it");
  }
  const std::string agent_sha256 = launch_hashes_->agent_sha256(job.executable);
  if (agent_sha256 != job.agent_sha256) {
    return refuse("the agent " + job.executable +
                  (agent_sha256.empty()
                       ? std::string(" is gone or unreadable since planning")
                       : " changed since planning (planned " + job.agent_sha256.substr(0, 12) +
                             ", found " + agent_sha256.substr(0, 12) + ")") +
                  "; run again to plan with it");
  }
  Job handed = job;
  if (has_model) {
    const std::string model_copy = (directory / fs::path(job.model_path).filename()).string();
    write_scratch_file(model_copy, model_bytes);
    handed.model_path = model_copy;
  }
  if (handed.params.contains("model")) handed.params["model"] = handed.model_path;
  const std::string job_text = job_document(handed).dump(2) + "\n";
  const std::string job_file = (directory / "job.json").string();
  write_scratch_file(job_file, job_text);
  outcome.job_sha256 = sha256_hex(job_text);

  ProcessSpec spec;
  spec.executable = job.executable;
  spec.arguments = {"--job", job_file};
  spec.working_directory = (directory / "work").string();
  spec.environment = sandbox::allowlisted_environment(spec.working_directory);
  spec.timeout = options_.timeout;
  spec.kill_grace = options_.kill_grace;
  spec.stdout_limit = options_.stdout_limit;
  spec.stderr_tail_limit = options_.stderr_tail_limit;
  std::unique_ptr<sandbox::Policy> policy;
  if (options_.confine) {
    policy = std::make_unique<sandbox::Policy>(base_policy_);
    policy->read_only = {directory.string()};
    policy->read_write = {spec.working_directory};
    spec.confinement = policy.get();
  }
  running_.emplace(processes_.start(spec), std::move(outcome));
}

std::vector<AgentOutcome> LocalExecutor::poll(std::chrono::milliseconds max_wait, int wake_fd) {
  std::vector<AgentOutcome> outcomes = std::move(refused_);
  refused_.clear();
  if (running_.empty() || !outcomes.empty()) max_wait = std::chrono::milliseconds(0);
  if (running_.empty()) return outcomes;
  for (auto& [id, result] : processes_.wait(max_wait, wake_fd)) {
    auto found = running_.find(id);
    AgentOutcome outcome = std::move(found->second);
    running_.erase(found);
    outcome.run = std::move(result);
    outcomes.push_back(std::move(outcome));
  }
  return outcomes;
}

void LocalExecutor::cancel() {
  // Agents killed by us measured nothing: they are not recorded.
  processes_.kill_all();
  running_.clear();
  refused_.clear();
}

}  // namespace proofline::orchestrator
