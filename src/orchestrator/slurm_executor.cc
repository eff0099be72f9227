#include "src/orchestrator/slurm_executor.h"

#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "src/common/error.h"
#include "src/common/last_line.h"
#include "src/common/sha256.h"
#include "src/orchestrator/process.h"
#include "src/orchestrator/run_loop.h"

namespace proofline::orchestrator {

using claims::Job;
using claims::job_document;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::chrono::seconds kClientTimeout{60};

// ---------------------------------------------------------------------------
// Running the Slurm client programs: argv, no shell, captured output.

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream directories(path ? path : "");
  std::string directory;
  while (std::getline(directories, directory, ':')) {
    if (directory.empty()) continue;
    const std::string candidate = directory + "/" + program;
    struct stat info {};
    if (::stat(candidate.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  return "";
}

ProcessResult run_client(const std::string& executable, const std::vector<std::string>& args) {
  ProcessSpec spec;
  spec.executable = executable;
  spec.arguments = args;
  spec.working_directory = "/";
  spec.timeout = kClientTimeout;
  return run_process(spec);
}

std::string trimmed(std::string text) {
  text.erase(text.find_last_not_of(" \t\r\n") + 1);
  text.erase(0, text.find_first_not_of(" \t\r\n"));
  return text;
}

// "sbatch exited with status 1: sbatch: error: invalid partition specified: x"
std::string client_failure(const std::string& name, const ProcessResult& run) {
  std::string why;
  if (run.termination == Termination::kSpawnFailed) return run.error;
  if (run.termination == Termination::kTimedOut) {
    why = name + " did not answer within " + std::to_string(kClientTimeout.count()) + " s";
  } else {
    why = name + " exited with status " + std::to_string(run.exit_status());
  }
  const std::string detail =
      trimmed(last_line(run.stderr_tail.empty() ? run.stdout_text : run.stderr_tail));
  return detail.empty() ? why : why + ": " + detail;
}

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// `scontrol show config` says "MaxArraySize            = 1001".
std::size_t max_array_size_of(const std::string& config) {
  std::stringstream lines(config);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.compare(0, 12, "MaxArraySize") != 0) continue;
    const std::string value = trimmed(line.substr(line.find('=') + 1));
    if (!value.empty() && value.find_first_not_of("0123456789") == std::string::npos)
      return std::max<std::size_t>(1, std::stoull(value));
  }
  return 1001;  // Slurm's default
}

// The confining launcher beside this program (src/sandbox/launcher_main.cc).
std::string launcher_path() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (error) return "";
  return (self.parent_path() / "proofline-confine").string();
}

}  // namespace

// The launcher's options for one job: its planned hash, the limits, the protected
// paths and its declared inputs (empty when the run is unconfined).
std::vector<std::string> SlurmExecutor::launch_arguments(const Job& job) const {
  if (!options_.confine) return {};
  const sandbox::Limits& limits = options_.limits;
  std::vector<std::string> args = {launcher_,
                                   "--sha256",
                                   job.agent_sha256,
                                   "--disk-limit",
                                   std::to_string(limits.disk_bytes),
                                   "--memory-limit",
                                   std::to_string(limits.address_space_bytes),
                                   "--max-processes",
                                   std::to_string(limits.max_processes),
                                   "--file-size-limit",
                                   std::to_string(limits.file_size_bytes),
                                   "--protect",
                                   spool_.directory()};
  for (const std::string& path : options_.protected_paths)
    args.insert(args.end(), {"--protect", path});
  if (job.extra_inputs.is_object())
    for (const auto& pattern : job.extra_inputs.items())
      for (const auto& file : pattern.value().items())
        args.insert(
            args.end(),
            {"--input", (fs::path(job.inputs_base) / file.key()).lexically_normal().string()});
  return args;
}

// One job as the run follows it.
struct SlurmExecutor::Tracked {
  ExecutorJob given;
  std::optional<TaskId> task;  // the task it runs as; none while waiting for submission
  std::string name;            // that task's array's job name
  std::size_t attempts = 0;
  std::optional<Clock::time_point> gone_since;  // when the task left the queue
};

SlurmExecutor::SlurmExecutor(const RunOptions& options, const SlurmOptions& slurm, SlurmTools tools)
    : options_(options),
      slurm_(slurm),
      tools_(std::move(tools)),
      spool_(slurm_spool_directory(slurm)) {
  if (options.confine) {
    launcher_ = launcher_path();
    if (launcher_.empty() || ::access(launcher_.c_str(), X_OK) != 0)
      throw EnvironmentError(
          "run: cannot confine batch jobs: no launcher at " +
          (launcher_.empty() ? std::string("/proc/self/exe's folder") : launcher_) +
          " (build proofline-confine; --unconfined runs them without it)");
  }
  for (const ArraySubmission& array : spool_.array_submissions()) {
    for (std::size_t i = 0; i < array.inputs_keys.size(); ++i) {
      Attempts& attempts = attempts_[array.inputs_keys[i]];
      attempts.task = TaskId{array.array_job_id, array.task_of(i)};
      attempts.name = array.name;
      ++attempts.count;
    }
  }
  // Without accounting storage sacct fails ("Slurm accounting storage is disabled").
  sacct_usable_ =
      !tools_.sacct.empty() &&
      run_client(tools_.sacct, {"--noheader", "--allocations", "--starttime=now", "--format=JobID"})
              .exit_status() == 0;
}

SlurmExecutor::~SlurmExecutor() = default;

std::size_t SlurmExecutor::capacity() const { return std::numeric_limits<std::size_t>::max(); }

// A job enters the run: from a result already in the spool, from a task still in
// the queue, or by a new submission at the next poll.
void SlurmExecutor::start(const ExecutorJob& given) {
  const Job& job = *given.job;
  auto tracked = std::make_unique<Tracked>();
  tracked->given = given;
  if (auto result =
          spool_.take_result(job.inputs_key, options_.stdout_limit, options_.stderr_tail_limit)) {
    return ingest(*tracked, *result);
  }
  const bool any_verdict = given.prior && given.prior->any;
  if (!any_verdict && !options_.force) {
    // A previous writer took this result and died before appending its verdict.
    if (auto orphan = spool_.ingested_result(job.inputs_key, options_.stdout_limit,
                                             options_.stderr_tail_limit)) {
      return ingest(*tracked, *orphan);
    }
  }
  const std::uint64_t ticket = given.ticket;
  const auto attempts = attempts_.find(job.inputs_key);
  if (attempts != attempts_.end() && attempts->second.task) {
    tracked->task = attempts->second.task;
    tracked->name = attempts->second.name;
    tracked->attempts = attempts->second.count;
    // Adopt the previous run's task while it is queued or running, or when it ended
    // and no verdict was recorded for it; a job whose ERROR is in the ledger is being
    // retried, so it is submitted afresh.
    if (!initial_states_) {
      std::vector<TaskId> known;
      for (const auto& [key, latest] : attempts_) known.push_back(*latest.task);
      initial_states_ = read_states(known);
    }
    const auto entry = initial_states_->find(*tracked->task);
    if (entry != initial_states_->end() && entry->second.name == tracked->name &&
        (is_active_state(entry->second.state) || !any_verdict)) {
      tracked_.emplace(ticket, std::move(tracked));
      return;
    }
    tracked->task.reset();
  }
  tracked_.emplace(ticket, std::move(tracked));
  waiting_.push_back(ticket);
}

std::size_t SlurmExecutor::array_size_limit() {
  if (slurm_.max_array_size > 0) return slurm_.max_array_size;
  if (max_array_size_ == 0) {
    const ProcessResult config = run_client(tools_.scontrol, {"show", "config"});
    if (config.termination != Termination::kExited || config.exit_code != 0)
      throw EnvironmentError("cannot read the Slurm configuration: " +
                             client_failure("scontrol show config", config));
    max_array_size_ = max_array_size_of(config.stdout_text);
  }
  return max_array_size_;
}

void SlurmExecutor::submit_waiting() {
  if (waiting_.empty()) return;
  // MaxArraySize bounds the tasks of an array, each running jobs_per_task jobs.
  const std::size_t chunk = array_size_limit() * std::max<std::size_t>(1, slurm_.jobs_per_task);
  for (std::size_t first = 0; first < waiting_.size(); first += chunk) {
    const std::size_t last = std::min(waiting_.size(), first + chunk);
    submit_array(std::vector<std::uint64_t>(waiting_.begin() + first, waiting_.begin() + last));
  }
  waiting_.clear();
}

// Stages every job's files, flushes them once, and submits them as one array whose
// task I runs the I-th.
void SlurmExecutor::submit_array(const std::vector<std::uint64_t>& tickets) {
  ArraySubmission array;
  array.jobs_per_task = std::max<std::size_t>(1, slurm_.jobs_per_task);
  for (std::uint64_t ticket : tickets) {
    const Job& job = *tracked_.at(ticket)->given.job;
    spool_.stage_job(job.inputs_key, job_document(job), job.executable, launch_arguments(job));
    array.inputs_keys.push_back(job.inputs_key);
  }
  array.submitted_ns = now_ns();
  std::string identity = std::to_string(array.submitted_ns);
  for (const std::string& key : array.inputs_keys) identity += "\n" + key;
  array.name = "proofline-" + sha256_hex(identity).substr(0, 16);
  const std::string manifest = spool_.write_manifest(array.name, array.inputs_keys);
  spool_.flush();

  std::vector<std::string> args = {"--parsable",
                                   "--job-name=" + array.name,
                                   "--array=0-" + std::to_string(array.task_count() - 1),
                                   "--output=" + spool_.slurm_output_pattern(),
                                   "--chdir=" + spool_.directory(),
                                   "--no-requeue",
                                   "--ntasks=1"};
  // A task runs its jobs one after another: its limit is theirs together.
  const auto per_task = static_cast<long>(array.jobs_per_task);
  const std::int64_t minutes =
      slurm_time_limit_minutes(options_.timeout * per_task, options_.kill_grace * per_task);
  if (minutes > 0) args.push_back("--time=" + std::to_string(minutes));
  if (!slurm_.partition.empty()) args.push_back("--partition=" + slurm_.partition);
  for (const std::string& arg : slurm_.sbatch_arguments) args.push_back(arg);
  const long long timeout_ms = options_.timeout.count() > 0 ? options_.timeout.count() : 0;
  args.insert(args.end(), {spool_.batch_script_path(), spool_.directory(), "--array", manifest,
                           std::to_string(timeout_ms), std::to_string(options_.kill_grace.count()),
                           std::to_string(array.jobs_per_task)});

  const ProcessResult run = run_client(tools_.sbatch, args);
  ++submissions_;
  const std::string printed = trimmed(run.stdout_text);
  const std::string id_text = printed.substr(0, printed.find(';'));  // "ID" or "ID;CLUSTER"
  if (run.termination != Termination::kExited || run.exit_code != 0 || id_text.empty() ||
      id_text.size() > 18 || id_text.find_first_not_of("0123456789") != std::string::npos) {
    const Job& first = *tracked_.at(tickets.front())->given.job;
    throw EnvironmentError("cannot submit " + std::to_string(tickets.size()) + " job" +
                           (tickets.size() == 1 ? "" : "s") + " (the first " + first.claim_id +
                           " " + first.roster_label() + "): " + client_failure("sbatch", run));
  }
  array.array_job_id = std::stoll(id_text);
  spool_.write_array_submission(array);
  for (std::size_t i = 0; i < tickets.size(); ++i) {
    Tracked& tracked = *tracked_.at(tickets[i]);
    tracked.task = TaskId{array.array_job_id, array.task_of(i)};
    tracked.name = array.name;
    ++tracked.attempts;
    tracked.gone_since.reset();
    Attempts& attempts = attempts_[array.inputs_keys[i]];
    attempts.task = tracked.task;
    attempts.name = array.name;
    attempts.count = tracked.attempts;
  }
}

// squeue's states, and sacct's for `wanted` tasks squeue no longer lists (Slurm
// forgets a finished job MinJobAge after it ended; accounting keeps it).
TaskStates SlurmExecutor::read_states(const std::vector<TaskId>& wanted) {
  const ProcessResult queue = run_client(
      tools_.squeue,
      std::vector<std::string>(std::begin(kSqueueArguments), std::end(kSqueueArguments)));
  if (queue.termination != Termination::kExited || queue.exit_code != 0)
    throw EnvironmentError("cannot read the Slurm queue: " + client_failure("squeue", queue));
  TaskStates states = parse_squeue(queue.stdout_text);
  if (!sacct_usable_) return states;
  std::set<std::int64_t> arrays;
  for (const TaskId& task : wanted) {
    if (states.count(task) == 0) arrays.insert(task.first);
  }
  if (arrays.empty()) return states;
  std::string ids;
  for (std::int64_t id : arrays) ids += (ids.empty() ? "" : ",") + std::to_string(id);
  const ProcessResult accounting =
      run_client(tools_.sacct, {"--noheader", "--parsable2", "--allocations", "--jobs=" + ids,
                                std::string("--format=") + kSacctFormat});
  if (accounting.termination != Termination::kExited || accounting.exit_code != 0) {
    sacct_usable_ = false;  // squeue alone from now on
    return states;
  }
  for (auto& [task, state] : parse_sacct(accounting.stdout_text)) states.emplace(task, state);
  return states;
}

std::vector<AgentOutcome> SlurmExecutor::poll(std::chrono::milliseconds max_wait, int wake_fd) {
  submit_waiting();
  if (ready_.empty() && last_query_) {
    const auto since = Clock::now() - *last_query_;
    if (since < slurm_.poll_interval) {
      const auto wait = std::min<Clock::duration>(slurm_.poll_interval - since, max_wait);
      struct pollfd fd {
        wake_fd, POLLIN, 0
      };
      ::poll(&fd, wake_fd >= 0 ? 1 : 0,
             static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(wait).count()));
      if (Clock::now() - *last_query_ < slurm_.poll_interval) return {};
    }
  }
  if (ready_.empty()) {
    std::vector<TaskId> wanted;
    std::vector<std::uint64_t> tickets;
    for (const auto& [ticket, tracked] : tracked_) {
      tickets.push_back(ticket);
      if (tracked->task) wanted.push_back(*tracked->task);
    }
    const TaskStates states = read_states(wanted);
    last_query_ = Clock::now();
    const std::vector<std::string> keys = spool_.committed_keys();
    const std::set<std::string> committed(keys.begin(), keys.end());
    for (std::uint64_t ticket : tickets) {
      const auto found = tracked_.find(ticket);
      if (found != tracked_.end()) check(*found->second, states, committed);
    }
    submit_waiting();  // resubmissions after node failures
  }
  std::vector<AgentOutcome> outcomes = std::move(ready_);
  ready_.clear();
  return outcomes;
}

void SlurmExecutor::check(Tracked& tracked, const TaskStates& states,
                          const std::set<std::string>& committed) {
  if (!tracked.task) return;  // waiting for its submission
  const Job& job = *tracked.given.job;
  const TaskId task = *tracked.task;
  const auto entry = states.find(task);
  const bool listed = entry != states.end() && entry->second.name == tracked.name;
  const std::string state = listed ? entry->second.state : "";
  const std::string task_job = "Slurm job " + task_text(task);

  if (committed.count(job.inputs_key) > 0) {
    if (auto result =
            spool_.take_result(job.inputs_key, options_.stdout_limit, options_.stderr_tail_limit)) {
      // The batch script commits nothing once it is signalled; a result that still
      // raced past scancel is the agent killed under us, not a measurement.
      if (state == "CANCELLED" && result->run.termination != Termination::kExited) {
        return fail(tracked, task_job + " was cancelled (scancel) before the agent finished");
      }
      return ingest(tracked, *result);
    }
  }
  if (listed && is_active_state(state)) {
    tracked.gone_since.reset();
    return;
  }
  // Finished without a result so far: give the file system a moment.
  if (!tracked.gone_since) tracked.gone_since = Clock::now();
  if (Clock::now() - *tracked.gone_since < slurm_.result_grace) return;

  if (!listed) {
    return fail(tracked, task_job + " is no longer known to Slurm and left no result in " +
                             spool_.directory());
  }
  if (state == "CANCELLED") {
    return fail(tracked, task_job + " was cancelled (scancel) before the agent finished");
  }
  if (is_node_failure_state(state)) {
    if (static_cast<int>(tracked.attempts) <= slurm_.max_retries) {
      tracked.task.reset();
      waiting_.push_back(tracked.given.ticket);
      return;
    }
    return fail(tracked, task_job + " ended " + state + " (reason " + entry->second.reason +
                             ") without a result, after " + std::to_string(tracked.attempts) +
                             " attempts");
  }
  std::string reason = task_job + " ended " + state;
  if (state == "TIMEOUT") reason += " (its Slurm time limit)";
  reason += " without a result";
  const std::string output = batch_output_line(task);
  if (!output.empty())
    reason += "; " + spool_.slurm_output_path(task.first, task.second) + ": " + output;
  fail(tracked, reason);
}

std::string SlurmExecutor::batch_output_line(const TaskId& task) const {
  std::ifstream in(spool_.slurm_output_path(task.first, task.second));
  std::string line, last;
  while (std::getline(in, line)) {
    if (!trimmed(line).empty()) last = trimmed(line);
  }
  return whole_words(last, 4096);
}

// The confinement is what the launcher on the compute node recorded, not what this
// process asked for.
void SlurmExecutor::ingest(Tracked& tracked, const SpoolResult& result) {
  if (!result.damage.empty())
    return fail(tracked, "the spool's result is damaged: " + result.damage);
  AgentOutcome outcome;
  outcome.ticket = tracked.given.ticket;
  outcome.ended = result.run;
  outcome.host = result.host;
  outcome.confinement = result.confinement;
  const std::uint64_t ticket = tracked.given.ticket;
  ready_.push_back(std::move(outcome));
  tracked_.erase(ticket);
}

void SlurmExecutor::fail(Tracked& tracked, const std::string& reason) {
  AgentOutcome outcome;
  outcome.ticket = tracked.given.ticket;
  outcome.ended = AgentError{reason};
  const std::uint64_t ticket = tracked.given.ticket;
  ready_.push_back(std::move(outcome));
  tracked_.erase(ticket);
}

void SlurmExecutor::cancel() {
  // Batch jobs already submitted keep running: a rerun collects their results.
  tracked_.clear();
  waiting_.clear();
  ready_.clear();
}

SlurmTools check_slurm(const std::string& partition) {
  SlurmTools tools;
  const std::pair<const char*, std::string*> programs[] = {{"sbatch", &tools.sbatch},
                                                           {"squeue", &tools.squeue},
                                                           {"scontrol", &tools.scontrol},
                                                           {"sinfo", &tools.sinfo}};
  tools.sacct = find_on_path("sacct");
  for (const auto& [name, path] : programs) {
    *path = find_on_path(name);
    if (path->empty()) {
      throw EnvironmentError(std::string("--executor slurm: ") + name +
                             " is not on PATH (is Slurm installed on this host?)");
    }
  }
  const ProcessResult ping = run_client(tools.scontrol, {"ping"});
  if (ping.termination != Termination::kExited || ping.exit_code != 0) {
    // scontrol ping says "Slurmctld(primary) at HOST is DOWN" first, then a banner.
    const std::string said = trimmed(ping.stdout_text.substr(0, ping.stdout_text.find('\n')));
    throw EnvironmentError("--executor slurm: the Slurm controller does not answer: " +
                           (said.empty() || ping.termination != Termination::kExited
                                ? client_failure("scontrol ping", ping)
                                : "scontrol ping: " + said));
  }
  if (!partition.empty()) {
    const ProcessResult info =
        run_client(tools.sinfo, {"--noheader", "--partition=" + partition, "--format=%P"});
    if (info.termination != Termination::kExited || info.exit_code != 0) {
      throw EnvironmentError("--executor slurm: cannot list partitions: " +
                             client_failure("sinfo", info));
    }
    if (trimmed(info.stdout_text).empty()) {
      throw InputError("--partition: expected a partition of this cluster, found '" + partition +
                       "' (sinfo lists no such partition)");
    }
  }
  return tools;
}

std::string slurm_spool_directory(const SlurmOptions& slurm) {
  const fs::path spool =
      slurm.spool_directory.empty() ? fs::path("proofline-spool") : fs::path(slurm.spool_directory);
  return fs::absolute(spool).lexically_normal().string();
}

std::string slurm_run_directory(const SlurmOptions& slurm) {
  return slurm_spool_directory(slurm) + "/run";
}

std::int64_t slurm_time_limit_minutes(std::chrono::milliseconds timeout,
                                      std::chrono::milliseconds kill_grace) {
  if (timeout.count() <= 0) return 0;
  const std::int64_t total_ms = timeout.count() + std::max<std::int64_t>(0, kill_grace.count());
  return (total_ms + 59999) / 60000 + 1;
}

RunSummary run_jobs_on_slurm(const std::vector<ClaimJobs>& work, ledger::Ledger& ledger,
                             const RunOptions& options, const SlurmOptions& slurm) {
  SlurmTools tools = check_slurm(slurm.partition);
  const std::string run_directory = options.run_directory.empty()
                                        ? slurm_run_directory(slurm)
                                        : fs::absolute(options.run_directory).string();
  std::error_code error;
  fs::create_directories(run_directory, error);
  if (error) throw_os_error(run_directory + ": cannot create the run directory", error.value());
  SlurmExecutor executor(options, slurm, std::move(tools));
  RunSummary summary = run_claims(work, ledger, executor, options);
  summary.run_directory = run_directory;
  return summary;
}

}  // namespace proofline::orchestrator
