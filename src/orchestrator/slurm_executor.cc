#include "orchestrator/slurm_executor.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "models/default_model.h"
#include "orchestrator/judge.h"
#include "orchestrator/process.h"
#include "orchestrator/progress_line.h"
#include "orchestrator/spool.h"
#include "orchestrator/stop_signals.h"
#include "orchestrator/verdict_recording.h"

namespace proofline::orchestrator {

// The vocabulary of claims/ (claims, jobs, verdict records).
using claims::Claim;
using claims::Job;
using claims::job_document;
using claims::Verdict;
using claims::VerdictRecord;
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

std::string last_line(const std::string& text) {
  const std::string t = trimmed(text);
  const std::size_t newline = t.rfind('\n');
  return newline == std::string::npos ? t : t.substr(newline + 1);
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
  const std::string detail = last_line(run.stderr_tail.empty() ? run.stdout_text : run.stderr_tail);
  return detail.empty() ? why : why + ": " + detail;
}

// ---------------------------------------------------------------------------
// The queue as squeue reports it.

struct QueueEntry {
  std::string name;
  std::string state;   // PENDING, RUNNING, COMPLETED, CANCELLED, NODE_FAIL, ...
  std::string reason;  // squeue %r
};

bool is_active(const std::string& state) {
  static const std::set<std::string> active = {
      "PENDING",     "RUNNING",      "CONFIGURING", "COMPLETING", "SUSPENDED", "REQUEUED",
      "REQUEUE_FED", "REQUEUE_HOLD", "RESIZING",    "SIGNALING",  "STAGE_OUT", "STOPPED"};
  return active.count(state) > 0;
}

bool is_node_failure(const std::string& state) {
  return state == "NODE_FAIL" || state == "BOOT_FAIL" || state == "PREEMPTED";
}

// Every job of ours Slurm still remembers (finished ones for MinJobAge), by id.
// `squeue --jobs` is not used: it fails outright when every id has been purged.
std::map<std::int64_t, QueueEntry> query_queue(const SlurmTools& tools) {
  const ProcessResult run =
      run_client(tools.squeue, {"--noheader", "--me", "--states=all", "--format=%i|%T|%r|%j"});
  if (run.termination != Termination::kExited || run.exit_code != 0) {
    throw InputError("cannot read the Slurm queue: " + client_failure("squeue", run));
  }
  std::map<std::int64_t, QueueEntry> queue;
  std::stringstream lines(run.stdout_text);
  std::string line;
  while (std::getline(lines, line)) {
    std::stringstream fields(line);
    std::string id, state, reason, name;
    if (!std::getline(fields, id, '|') || !std::getline(fields, state, '|') ||
        !std::getline(fields, reason, '|') || !std::getline(fields, name)) {
      continue;
    }
    // Array tasks ("123_4") and heterogeneous components are never ours.
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) continue;
    queue[std::stoll(id)] = QueueEntry{name, state, reason};
  }
  return queue;
}

// ---------------------------------------------------------------------------

// A job's name in the queue: recognisable, and tied to its inputs_key so that a
// rerun can tell its own live jobs from a recycled job id.
std::string slurm_job_name(const Job& job) { return "proofline-" + job.inputs_key.substr(0, 16); }

// One job as the run follows it.
struct Tracked {
  const Job* job = nullptr;
  std::size_t claim_index = 0;
  Submission submission;
  std::optional<Clock::time_point> gone_since;  // when the current job left the queue
  bool done = false;
};

class SlurmRun {
 public:
  SlurmRun(const std::vector<ClaimJobs>& work, ledger::Ledger& ledger, const RunOptions& options,
           const SlurmOptions& slurm, SlurmTools tools)
      : work_(work),
        ledger_(ledger),
        options_(options),
        slurm_(slurm),
        tools_(std::move(tools)),
        spool_(slurm_spool_directory(slurm)) {}

  RunSummary run();

 private:
  void prepare();
  void start(Tracked& tracked, const std::map<std::int64_t, QueueEntry>& queue);
  void submit(Tracked& tracked);
  void poll(const std::map<std::int64_t, QueueEntry>& queue);
  void ingest(Tracked& tracked, const SpoolResult& result);
  void record_error(Tracked& tracked, const std::string& reason);
  void append(Tracked& tracked, const VerdictRecord& verdict);
  void show_progress();
  std::string batch_output_line(std::int64_t slurm_job_id) const;

  const std::vector<ClaimJobs>& work_;
  ledger::Ledger& ledger_;
  const RunOptions& options_;
  const SlurmOptions& slurm_;
  const SlurmTools tools_;
  const Spool spool_;
  std::vector<PriorVerdicts> priors_;
  std::vector<Tracked> tracked_;
  std::string run_directory_;
  bool model_written_ = false;
  RunSummary summary_;
  Clock::time_point started_ = Clock::now();
  std::optional<ProgressLine> progress_;  // from prepare() on, when the total is known
};

void SlurmRun::prepare() {
  run_directory_ = options_.run_directory.empty() ? slurm_run_directory(slurm_)
                                                  : fs::absolute(options_.run_directory).string();
  summary_.run_directory = run_directory_;
  std::error_code error;
  fs::create_directories(run_directory_, error);
  if (error)
    throw InputError(run_directory_ + ": cannot create the run directory: " + error.message());

  for (std::size_t c = 0; c < work_.size(); ++c) {
    const Claim& claim = work_[c].claim;
    priors_.push_back(prior_verdicts(ledger_, claim.id));
  }
  for (std::size_t c = 0; c < work_.size(); ++c) {
    for (const Job& job : work_[c].jobs) {
      ++summary_.planned;
      const auto prior = priors_[c].find({job.claim_version, job.inputs_key});
      if (!options_.force && prior != priors_[c].end() && prior->second.measured) {
        ++summary_.skipped;
        if (options_.on_job) options_.on_job(job, skipped_record(job, prior->second), true);
        continue;
      }
      Tracked tracked;
      tracked.job = &job;
      tracked.claim_index = c;
      tracked_.push_back(std::move(tracked));
    }
  }
  progress_.emplace(options_.progress, tracked_.size(), "in Slurm");
}

// A job enters the run: from a result already in the spool, from a batch job
// still in the queue, or by a new submission.
void SlurmRun::start(Tracked& tracked, const std::map<std::int64_t, QueueEntry>& queue) {
  const Job& job = *tracked.job;
  if (!job.problem.empty()) return record_error(tracked, job.problem);  // agent or model gone
  if (auto result =
          spool_.take_result(job.inputs_key, options_.stdout_limit, options_.stderr_tail_limit)) {
    ingest(tracked, *result);
    return;
  }
  const PriorVerdicts& priors = priors_[tracked.claim_index];
  const auto prior = priors.find({job.claim_version, job.inputs_key});
  const bool any_verdict = prior != priors.end() && prior->second.any;
  if (!any_verdict && !options_.force) {
    // A previous writer took this result and died before appending its verdict.
    if (auto orphan = spool_.ingested_result(job.inputs_key, options_.stdout_limit,
                                             options_.stderr_tail_limit)) {
      ingest(tracked, *orphan);
      return;
    }
  }
  if (auto submission = spool_.read_submission(job.inputs_key)) {
    tracked.submission = *submission;
    // Adopt the previous run's batch job while it is queued or running, or when it
    // ended and no verdict was recorded for it; a job whose ERROR is in the ledger is
    // being retried, so it is submitted afresh.
    const auto entry = queue.find(
        tracked.submission.slurm_job_ids.empty() ? -1 : tracked.submission.slurm_job_ids.back());
    if (entry != queue.end() && entry->second.name == slurm_job_name(job) &&
        (is_active(entry->second.state) || !any_verdict)) {
      return;
    }
  } else {
    tracked.submission.inputs_key = job.inputs_key;
    tracked.submission.claim_id = job.claim_id;
  }
  submit(tracked);
}

void SlurmRun::submit(Tracked& tracked) {
  const Job& job = *tracked.job;
  if (job.model_path == default_model_path_in(run_directory_) && !model_written_ &&
      !fs::exists(job.model_path)) {
    write_file_atomically(job.model_path, models::default_model_xml());
    model_written_ = true;
  }
  spool_.write_job_document(job.inputs_key, job_document(job));

  std::vector<std::string> args = {"--parsable",
                                   "--job-name=" + slurm_job_name(job),
                                   "--output=" + spool_.slurm_output_pattern(),
                                   "--chdir=" + spool_.directory(),
                                   "--no-requeue",
                                   "--ntasks=1"};
  const std::int64_t minutes = slurm_time_limit_minutes(options_.timeout, options_.kill_grace);
  if (minutes > 0) args.push_back("--time=" + std::to_string(minutes));
  if (!slurm_.partition.empty()) args.push_back("--partition=" + slurm_.partition);
  for (const std::string& arg : slurm_.sbatch_arguments) args.push_back(arg);
  const long long timeout_ms = options_.timeout.count() > 0 ? options_.timeout.count() : 0;
  args.insert(args.end(),
              {spool_.batch_script_path(), spool_.directory(), job.inputs_key, job.executable,
               std::to_string(timeout_ms), std::to_string(options_.kill_grace.count())});

  const ProcessResult run = run_client(tools_.sbatch, args);
  const std::string printed = trimmed(run.stdout_text);
  const std::string id_text = printed.substr(0, printed.find(';'));  // "ID" or "ID;CLUSTER"
  if (run.termination != Termination::kExited || run.exit_code != 0 || id_text.empty() ||
      id_text.find_first_not_of("0123456789") != std::string::npos) {
    throw InputError("cannot submit " + job.claim_id + " " + job.roster_label() + ": " +
                     client_failure("sbatch", run));
  }
  tracked.submission.slurm_job_ids.push_back(std::stoll(id_text));
  spool_.write_submission(tracked.submission);
  tracked.gone_since.reset();
}

void SlurmRun::poll(const std::map<std::int64_t, QueueEntry>& queue) {
  for (Tracked& tracked : tracked_) {
    if (tracked.done) continue;
    const Job& job = *tracked.job;
    if (tracked.submission.slurm_job_ids.empty()) continue;
    const std::int64_t id = tracked.submission.slurm_job_ids.back();
    const auto entry = queue.find(id);
    const bool listed = entry != queue.end() && entry->second.name == slurm_job_name(job);
    const std::string state = listed ? entry->second.state : "";

    if (auto result =
            spool_.take_result(job.inputs_key, options_.stdout_limit, options_.stderr_tail_limit)) {
      // The batch script commits nothing once it is signalled; a result that still
      // raced past scancel is the agent killed under us, not a measurement.
      if (state == "CANCELLED" && result->run.termination != Termination::kExited) {
        record_error(tracked, "Slurm job " + std::to_string(result->slurm_job_id) +
                                  " was cancelled (scancel) before the agent finished");
      } else {
        ingest(tracked, *result);
      }
      continue;
    }
    if (listed && is_active(state)) {
      tracked.gone_since.reset();
      continue;
    }
    // Finished without a result so far: give the file system a moment.
    if (!tracked.gone_since) tracked.gone_since = Clock::now();
    if (Clock::now() - *tracked.gone_since < slurm_.result_grace) continue;

    const std::string job_text = "Slurm job " + std::to_string(id);
    const std::size_t attempts = tracked.submission.slurm_job_ids.size();
    if (!listed) {
      record_error(tracked, job_text + " is no longer known to Slurm and left no result in " +
                                spool_.directory());
    } else if (state == "CANCELLED") {
      record_error(tracked, job_text + " was cancelled (scancel) before the agent finished");
    } else if (is_node_failure(state)) {
      if (static_cast<int>(attempts) <= slurm_.max_retries) {
        submit(tracked);
      } else {
        record_error(tracked, job_text + " ended " + state + " (reason " + entry->second.reason +
                                  ") without a result, after " + std::to_string(attempts) +
                                  " attempts");
      }
    } else {
      std::string reason = job_text + " ended " + state;
      if (state == "TIMEOUT") reason += " (its Slurm time limit)";
      reason += " without a result";
      const std::string output = batch_output_line(id);
      if (!output.empty()) reason += "; " + spool_.slurm_output_path(id) + ": " + output;
      record_error(tracked, reason);
    }
  }
}

std::string SlurmRun::batch_output_line(std::int64_t slurm_job_id) const {
  std::ifstream in(spool_.slurm_output_path(slurm_job_id));
  std::string line, last;
  while (std::getline(in, line)) {
    if (!trimmed(line).empty()) last = trimmed(line);
  }
  return last.size() > 200 ? last.substr(0, 200) + "..." : last;
}

void SlurmRun::ingest(Tracked& tracked, const SpoolResult& result) {
  const Job& job = *tracked.job;
  const JudgeContext context = judge_context(work_[tracked.claim_index].claim, job);
  VerdictRecord record = record_for(job);
  record.provenance.host = result.host;
  // proofline-batch.sh confines nothing; `run` demands --unconfined for Slurm.
  record.provenance.confinement = "unconfined";
  append(tracked, judge_run(context, result.run, std::move(record)));
}

void SlurmRun::record_error(Tracked& tracked, const std::string& reason) {
  VerdictRecord record = record_for(*tracked.job);
  record.provenance.confinement = "unconfined";
  append(tracked, error_record(reason, std::move(record)));
}

void SlurmRun::append(Tracked& tracked, const VerdictRecord& given) {
  VerdictRecord verdict = given;
  const auto prior =
      priors_[tracked.claim_index].find({tracked.job->claim_version, tracked.job->inputs_key});
  if (options_.force && prior != priors_[tracked.claim_index].end() && prior->second.measured)
    verdict.rerun_of = prior->second.seq;
  tracked.done = true;
  if (!append_verdict(ledger_, *tracked.job, verdict)) {
    ++summary_.skipped;  // another run recorded it first
    return;
  }
  ++summary_.recorded;
  if (verdict.verdict == Verdict::kError) ++summary_.errors;
  if (options_.on_job) {
    progress_->clear();
    options_.on_job(*tracked.job, verdict, false);
  }
}

void SlurmRun::show_progress() {
  std::size_t waiting = 0;
  for (const Tracked& tracked : tracked_) waiting += tracked.done ? 0 : 1;
  progress_->update(summary_.recorded, waiting, summary_.errors, Clock::now() - started_);
}

RunSummary SlurmRun::run() {
  prepare();
  StopSignals stop;
  const std::map<std::int64_t, QueueEntry> queue = query_queue(tools_);
  for (Tracked& tracked : tracked_) {
    if (stop.received() != 0) break;
    start(tracked, queue);
  }
  // Jobs a previous run submitted are adopted when the queue still holds them; the
  // first poll finds the others' results or their end.
  auto unfinished = [&] {
    std::size_t n = 0;
    for (const Tracked& tracked : tracked_) n += tracked.done ? 0 : 1;
    return n;
  };
  while (unfinished() > 0 && stop.received() == 0) {
    show_progress();
    poll(query_queue(tools_));
    if (unfinished() == 0) break;
    const Clock::time_point wake = Clock::now() + slurm_.poll_interval;
    while (Clock::now() < wake && stop.received() == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  progress_->clear();
  if (stop.received() != 0) {
    summary_.interrupted = true;
    summary_.signal = stop.received();
    summary_.not_run = unfinished();
  }
  summary_.elapsed = Clock::now() - started_;
  return summary_;
}

}  // namespace

SlurmTools check_slurm(const std::string& partition) {
  SlurmTools tools;
  const std::pair<const char*, std::string*> programs[] = {{"sbatch", &tools.sbatch},
                                                           {"squeue", &tools.squeue},
                                                           {"scontrol", &tools.scontrol},
                                                           {"sinfo", &tools.sinfo}};
  for (const auto& [name, path] : programs) {
    *path = find_on_path(name);
    if (path->empty()) {
      throw InputError(std::string("--executor slurm: ") + name +
                       " is not on PATH (is Slurm installed on this host?)");
    }
  }
  const ProcessResult ping = run_client(tools.scontrol, {"ping"});
  if (ping.termination != Termination::kExited || ping.exit_code != 0) {
    // scontrol ping says "Slurmctld(primary) at HOST is DOWN" first, then a banner.
    const std::string said = trimmed(ping.stdout_text.substr(0, ping.stdout_text.find('\n')));
    throw InputError("--executor slurm: the Slurm controller does not answer: " +
                     (said.empty() || ping.termination != Termination::kExited
                          ? client_failure("scontrol ping", ping)
                          : "scontrol ping: " + said));
  }
  if (!partition.empty()) {
    const ProcessResult info =
        run_client(tools.sinfo, {"--noheader", "--partition=" + partition, "--format=%P"});
    if (info.termination != Termination::kExited || info.exit_code != 0) {
      throw InputError("--executor slurm: cannot list partitions: " +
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
  SlurmRun run(work, ledger, options, slurm, std::move(tools));
  return run.run();
}

}  // namespace proofline::orchestrator
