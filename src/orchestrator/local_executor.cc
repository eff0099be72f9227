#include "src/orchestrator/local_executor.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <tuple>

#include "src/common/error.h"
#include "src/common/sha256.h"
#include "src/models/default_model.h"
#include "src/sandbox/job_view.h"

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

// Agent binaries read and hashed at launch: the bytes kept are the bytes hashed, and
// they are what a confined agent runs. A path is read again when its inode, size or
// change time differ (a user cannot set the change time back); either way the hash
// is of the bytes held, so a file swapped during the read is caught by the hash.
class LocalExecutor::SealedAgents {
 public:
  struct Sealed {
    std::string bytes;
    std::string sha256;  // empty: gone or unreadable
  };
  const Sealed& get(const std::string& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) return gone_;
    Key key{path,         info.st_dev,         info.st_ino,
            info.st_size, info.st_ctim.tv_sec, info.st_ctim.tv_nsec};
    auto found = cache_.find(key);
    if (found != cache_.end()) return found->second;
    Sealed sealed;
    try {
      sealed.bytes = read_whole_file(path);
      sealed.sha256 = sha256_hex(sealed.bytes);
    } catch (const std::exception&) {
      return gone_;
    }
    return cache_.emplace(key, std::move(sealed)).first->second;
  }

 private:
  using Key = std::tuple<std::string, dev_t, ino_t, off_t, time_t, long>;
  std::map<Key, Sealed> cache_;
  const Sealed gone_{};
};

// A confined job's own part of the view: the bytes its entries point to and the
// policy that lists them.
struct LocalExecutor::ConfinedView {
  std::string job_text;
  std::string model_bytes;
  sandbox::Policy policy;
};

LocalExecutor::LocalExecutor(const RunOptions& options, std::string run_directory)
    : options_(options),
      run_directory_(std::move(run_directory)),
      workers_(agents_at_once(options)),
      sealed_agents_(std::make_unique<SealedAgents>()) {
  if (!options.confine) return;
  const sandbox::Support& support = sandbox::probe();
  if (!support.usable())
    throw EnvironmentError("run: cannot confine the agents: " + support.problem +
                           " (--unconfined runs them without confinement)");
  // Built once per run: the protected set, the system part of every view, and the
  // empty directory each job's view is mounted on in its own mount namespace.
  protected_ = options.protected_paths;
  protected_.push_back(run_directory_);
  system_view_ = sandbox::system_view(protected_);
  staging_ = run_directory_ + "/view";
  std::error_code error;
  fs::create_directory(staging_, error);
  if (error) throw_os_error(staging_ + ": cannot create the view's mount point", error.value());
  confinement_ = sandbox::describe(support, options.limits);
}

LocalExecutor::~LocalExecutor() {
  // A reaper still exiting keeps its own bind of it, whatever becomes of the host's.
  if (held_etc_.empty()) return;
  std::error_code ignored;
  fs::remove_all(held_etc_, ignored);
}

// From the run's kJobsBeforeHolding-th confined job on, the views bind the system
// part's /etc from a directory of the run's own (sandbox::held_on_host), written once:
// one mount per job in place of a file or link per entry, at the price of that
// directory (about 0.7 ms on this machine's disk), which a run of a few jobs would
// not win back. Views already prepared keep the part they were given (both stay until
// this executor goes). Should the directory not be written, the run goes on with the
// views made in each job's tmpfs, which show the same.
const std::vector<sandbox::ViewEntry>& LocalExecutor::fixed_view_for_next_job() {
  if (++confined_started_ < kJobsBeforeHolding || tried_holding_)
    return held_etc_.empty() ? system_view_ : held_view_;
  tried_holding_ = true;
  std::string held = run_directory_ + "/etc.XXXXXX";
  if (::mkdtemp(held.data()) == nullptr) return system_view_;
  std::string ignored_reason;
  if (!sandbox::held_on_host(system_view_, "/etc", held, &held_view_, &ignored_reason)) {
    std::error_code ignored;
    fs::remove_all(held, ignored);
    return system_view_;
  }
  held_etc_ = held;
  return held_view_;
}

void LocalExecutor::start(const ExecutorJob& given) {
  const Job& job = *given.job;
  AgentOutcome outcome;
  outcome.ticket = given.ticket;
  outcome.confinement = confinement_;
  auto refuse = [&](const std::string& why) {
    outcome.ended = AgentError{why};
    refused_.push_back(std::move(outcome));
  };
  std::string model_bytes;
  const bool has_model = !job.model_path.empty();  // a claim with no study has no robot
  try {
    if (has_model) model_bytes = read_whole_file(job.model_path);
  } catch (const Error& failure) {
    // Gone (InputError) or unreadable (EnvironmentError): this job's ERROR alone.
    return refuse(std::string("the model is gone since planning: ") + failure.what());
  }
  const std::string model_sha256 = has_model ? sha256_hex(model_bytes) : std::string();
  if (model_sha256 != job.model_sha256) {
    return refuse("the model " + job.model_path + " changed since planning (planned " +
                  job.model_sha256.substr(0, 12) + ", found " + model_sha256.substr(0, 12) +
                  "); run again to plan with it");
  }
  const SealedAgents::Sealed& agent = sealed_agents_->get(job.executable);
  if (agent.sha256 != job.agent_sha256) {
    return refuse("the agent " + job.executable +
                  (agent.sha256.empty()
                       ? std::string(" is gone or unreadable since planning")
                       : " changed since planning (planned " + job.agent_sha256.substr(0, 12) +
                             ", found " + agent.sha256.substr(0, 12) + ")") +
                  "; run again to plan with it");
  }
  if (options_.confine) return start_confined(given, std::move(outcome), agent.bytes, model_bytes);
  start_unconfined(given, std::move(outcome), model_bytes);
}

// What a reason names instead of the job directory's paths, which are gone once the
// job ends: the model copy is named by the file it was copied from (the embedded
// model by its own name: its file is the run's temporary copy), the directory's other
// files by their names in it (job.json, work/...).
std::vector<std::pair<std::string, std::string>> LocalExecutor::shown_job_paths(
    const std::string& job_directory, const std::string& model_name, const Job& job) const {
  std::vector<std::pair<std::string, std::string>> paths;
  if (!model_name.empty()) {
    const bool embedded = !job.params.contains("model");
    paths.emplace_back(
        job_directory + "/" + model_name,
        embedded ? "the embedded model " + models::default_model_name() : job.model_path);
  }
  paths.emplace_back(job_directory + "/", "");
  paths.emplace_back(job_directory, "the job directory");
  return paths;
}

// The job's view: nothing of it is on the host; it vanishes with the job's namespaces.
void LocalExecutor::start_confined(const ExecutorJob& given, AgentOutcome outcome,
                                   const std::string& agent_bytes, const std::string& model_bytes) {
  const Job& job = *given.job;
  sandbox::JobView view;
  view.job_directory = run_directory_ + "/job";
  view.agent_path = job.executable;
  view.agent_bytes = &agent_bytes;
  const bool script = sandbox::is_script(agent_bytes);
  const std::string key = (script ? "script " : "binary ") + job.executable;
  auto cached = folders_.find(key);
  if (cached == folders_.end())
    cached =
        folders_.emplace(key, sandbox::agent_folder_view(job.executable, script, protected_)).first;
  view.agent_folder = &cached->second;
  const std::vector<sandbox::ViewEntry>& fixed = fixed_view_for_next_job();
  view.fixed = &fixed;
  if (job.extra_inputs.is_object()) {
    std::vector<std::string> inputs;
    for (const auto& pattern : job.extra_inputs.items())
      for (const auto& file : pattern.value().items())
        inputs.push_back((fs::path(job.inputs_base) / file.key()).lexically_normal().string());
    view.inputs = sandbox::view_of(inputs, protected_);
  }
  nlohmann::json document = job_document(job);
  const std::string model_name = sandbox::point_at_model_copy(view.job_directory, &document);
  auto own = std::make_unique<ConfinedView>();
  own->job_text = document.dump(2) + "\n";
  outcome.job_sha256 = sha256_hex(own->job_text);
  view.files = {{"job.json", &own->job_text}};
  if (!model_name.empty()) {
    own->model_bytes = model_bytes;
    view.files.push_back({model_name, &own->model_bytes});
  }
  outcome.job_paths = shown_job_paths(view.job_directory, model_name, job);

  sandbox::Policy& policy = own->policy;
  policy.staging = staging_;
  policy.fixed = &fixed;
  policy.entries = sandbox::job_entries(view);
  policy.work = sandbox::work_of(view);
  policy.limits = options_.limits;
  ProcessSpec spec = base_spec();
  spec.executable = job.executable;
  spec.exec_file = sandbox::exec_file_of(view);
  spec.arguments = {"--job", view.job_directory + "/job.json"};
  spec.working_directory = policy.work;
  spec.environment = sandbox::allowlisted_environment(policy.work);
  spec.confinement = &policy;
  spec.held = true;
  const ProcessSet::Id id = processes_.start(spec);
  views_.emplace(id, std::move(own));
  running_.emplace(id, std::move(outcome));
  prepared_.push_back(id);
  release_prepared();
}

// Starts prepared agents while fewer than `jobs` run.
void LocalExecutor::release_prepared() {
  while (!prepared_.empty() && agents_ < workers_) {
    processes_.release(prepared_.front());
    prepared_.pop_front();
    ++agents_;
  }
}

// The job's private directory: its own job.json and model copy and work/ (cwd, HOME,
// TMPDIR). Nothing stops an unconfined agent from writing elsewhere.
void LocalExecutor::start_unconfined(const ExecutorJob& given, AgentOutcome outcome,
                                     const std::string& model_bytes) {
  const Job& job = *given.job;
  const fs::path directory =
      fs::path(run_directory_) / (std::to_string(++serial_) + "-" + directory_safe(job.claim_id) +
                                  "-" + job.roster_label() + "-" + job.inputs_key.substr(0, 12));
  std::error_code error;
  fs::create_directory(directory, error);
  if (!error) fs::create_directory(directory / "work", error);
  if (error)
    throw_os_error(directory.string() + ": cannot create the job directory", error.value());
  nlohmann::json document = job_document(job);
  const std::string model_name = sandbox::point_at_model_copy(directory.string(), &document);
  if (!model_name.empty()) write_scratch_file((directory / model_name).string(), model_bytes);
  const std::string job_text = document.dump(2) + "\n";
  const std::string job_file = (directory / "job.json").string();
  write_scratch_file(job_file, job_text);
  outcome.job_sha256 = sha256_hex(job_text);
  outcome.job_paths = shown_job_paths(directory.string(), model_name, job);
  ProcessSpec spec = base_spec();
  spec.executable = job.executable;
  spec.arguments = {"--job", job_file};
  spec.working_directory = (directory / "work").string();
  spec.environment = sandbox::allowlisted_environment(spec.working_directory);
  running_.emplace(processes_.start(spec), std::move(outcome));
  ++agents_;
}

ProcessSpec LocalExecutor::base_spec() const {
  ProcessSpec spec;
  spec.timeout = options_.timeout;
  spec.kill_grace = options_.kill_grace;
  spec.stdout_limit = options_.stdout_limit;
  spec.stderr_tail_limit = options_.stderr_tail_limit;
  return spec;
}

std::vector<AgentOutcome> LocalExecutor::poll(std::chrono::milliseconds max_wait, int wake_fd) {
  std::vector<AgentOutcome> outcomes = std::move(refused_);
  refused_.clear();
  if (running_.empty() || !outcomes.empty()) max_wait = std::chrono::milliseconds(0);
  if (running_.empty()) return outcomes;
  std::vector<std::pair<ProcessSet::Id, ProcessResult>> finished =
      processes_.wait(max_wait, wake_fd);
  for (const auto& [id, result] : finished) {
    const auto held = std::find(prepared_.begin(), prepared_.end(), id);
    if (held != prepared_.end()) {
      prepared_.erase(held);  // its setup failed before it was started
    } else {
      --agents_;
    }
    views_.erase(id);
  }
  // The next agents start before their predecessors' verdicts are judged and recorded.
  release_prepared();
  for (auto& [id, result] : finished) {
    auto found = running_.find(id);
    AgentOutcome outcome = std::move(found->second);
    running_.erase(found);
    if (result.disk_full) {
      // Whatever it printed was computed without room to work: not a measurement.
      const std::uint64_t limit = options_.limits.disk_bytes == 0
                                      ? sandbox::Limits::kDefaultDiskBytes
                                      : options_.limits.disk_bytes;
      outcome.ended =
          AgentError{"the agent filled its work directory (--disk-limit " + std::to_string(limit) +
                     " bytes); " + std::string(to_string(result.termination)) + " with status " +
                     std::to_string(result.exit_status())};
    } else {
      outcome.ended = std::move(result);
    }
    outcomes.push_back(std::move(outcome));
  }
  return outcomes;
}

void LocalExecutor::cancel() {
  // Agents killed by us measured nothing: they are not recorded.
  processes_.kill_all();
  views_.clear();  // every reaper is gone
  prepared_.clear();
  agents_ = 0;
  running_.clear();
  refused_.clear();
}

}  // namespace proofline::orchestrator
