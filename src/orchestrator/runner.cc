#include "orchestrator/runner.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <thread>
#include <tuple>

#include "common/build_info.h"
#include "common/input_error.h"
#include "common/sha256.h"
#include "models/default_model.h"
#include "orchestrator/judge.h"
#include "orchestrator/process.h"
#include "orchestrator/progress_line.h"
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

std::string host_name() {
  char name[256] = {0};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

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
  if (!out) throw InputError(path + ": cannot write: " + std::strerror(errno));
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw InputError(path + ": cannot read: " + std::strerror(errno));
  if (!in.is_open()) throw InputError(path + ": cannot open: " + std::strerror(errno));
  return bytes;
}

struct Prepared {
  const Job* job;
  std::size_t claim_index;
  ledger::LeaseGrant lease;  // taken at launch
};

// Agent binaries hashed at launch, each once while its inode, size and change time
// stay the same (the change time cannot be set back by a user).
class LaunchHashes {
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

// How long a lease holds for a holder on another host: the agent's time limit and
// its kill grace, with a margin; a week when the agent has no limit.
std::int64_t lease_ttl_seconds(const RunOptions& options) {
  if (options.timeout.count() <= 0) return 7 * 24 * 3600;
  return std::chrono::duration_cast<std::chrono::seconds>(options.timeout + options.kill_grace)
             .count() +
         300;
}

}  // namespace

std::string default_model_path_in(const std::string& run_directory) {
  return (fs::path(run_directory) / models::default_model_name()).string();
}

std::string make_run_directory(const std::string& parent) {
  std::string base = parent;
  if (base.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    base = (tmp && *tmp) ? tmp : "/tmp";
  }
  std::error_code error;
  fs::create_directories(base, error);
  std::string pattern = (fs::absolute(base, error) / "proofline-run-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw InputError(base + ": cannot create a run directory: " + std::strerror(errno));
  return pattern;
}

std::vector<std::string> ledger_protected_paths(const std::string& ledger_path) {
  std::error_code error;
  const fs::path ledger = fs::absolute(ledger_path, error);
  std::vector<std::string> paths = {ledger.string()};
  for (const char* suffix : {"-wal", "-shm", "-journal"}) paths.push_back(ledger.string() + suffix);
  const std::string name = ledger.filename().string();
  for (fs::directory_iterator it(ledger.parent_path(), error), end; !error && it != end;
       it.increment(error)) {
    const std::string entry = it->path().filename().string();
    if (entry.size() > name.size() && entry.compare(0, name.size(), name) == 0)
      paths.push_back(it->path().string());
  }
  return paths;
}

VerdictRecord record_for(const Job& job) {
  VerdictRecord record;
  record.claim_hash = job.claim_hash;
  record.claim_version = job.claim_version;
  record.role = job.role;
  record.roster_index = job.roster_index;
  record.agent = job.agent.agent;
  record.params = job.params;
  record.inputs_key = job.inputs_key;
  record.provenance.agent_path = job.executable;
  record.provenance.agent_sha256 = job.agent_sha256;
  record.provenance.model_path = job.model_path;
  record.provenance.model_sha256 = job.model_sha256;
  record.provenance.project_commit = project_commit();
  record.provenance.claim_commit = job.claim_commit;
  record.provenance.host = host_name();
  return record;
}

RunSummary run_jobs(const std::vector<ClaimJobs>& work, ledger::Ledger& ledger,
                    const RunOptions& options) {
  const Clock::time_point started = Clock::now();
  RunSummary summary;
  summary.run_directory =
      options.run_directory.empty() ? make_run_directory("") : options.run_directory;
  const std::string model_path = default_model_path_in(summary.run_directory);
  // The default model's planned path stays a real file (provenance names it); each
  // job still gets its own copy.
  bool model_written = fs::exists(model_path);

  std::deque<Prepared> pending;
  for (std::size_t c = 0; c < work.size(); ++c) {
    const Claim& claim = work[c].claim;
    const PriorVerdicts priors = options.force ? PriorVerdicts{} : prior_verdicts(ledger, claim.id);
    for (const Job& job : work[c].jobs) {
      ++summary.planned;
      const auto prior = priors.find({job.claim_version, job.inputs_key});
      if (prior != priors.end() && prior->second.measured) {
        ++summary.skipped;
        if (options.on_job) options.on_job(job, skipped_record(job, prior->second), true);
        continue;
      }
      pending.push_back({&job, c, {}});
    }
  }

  const std::size_t workers = options.jobs > 0 ? static_cast<std::size_t>(options.jobs)
                                               : std::max(1u, std::thread::hardware_concurrency());
  StopSignals stop;
  ProcessSet processes;
  std::map<ProcessSet::Id, Prepared> running;
  ProgressLine progress(options.progress, summary.planned - summary.skipped, "running");
  std::size_t serial = 0;
  struct Launched {
    std::string job_sha256;
  };
  std::map<ProcessSet::Id, Launched> launched;

  // Confinement: every job's policy shares the read grants, computed once.
  sandbox::Policy base_policy;
  std::unique_ptr<sandbox::OpenedGrants> opened_grants;
  nlohmann::json confinement = "unconfined";
  if (options.confine) {
    const sandbox::Support& support = sandbox::probe();
    if (!support.usable())
      throw InputError("run: cannot confine the agents: " + support.problem +
                       " (--unconfined runs them without confinement)");
    std::vector<std::string> protect = options.protected_paths;
    protect.push_back(summary.run_directory);
    for (const std::string& path : sandbox::always_protected()) protect.push_back(path);
    base_policy.readable = sandbox::readable_roots(protect);
    opened_grants = std::make_unique<sandbox::OpenedGrants>(base_policy.readable);
    base_policy.readable_opened = opened_grants.get();
    base_policy.limits = options.limits;
    confinement = sandbox::describe(support, options.limits);
  }
  LaunchHashes launch_hashes;
  std::vector<std::pair<ProcessResult, Prepared>> refused;  // inputs changed since planning

  // The job's private directory: its own job.json and model copy, read-only to the
  // agent, and work/ (cwd, HOME, TMPDIR), the only place it may write.
  // A job another run recorded meanwhile, or is running now, is skipped.
  auto launch = [&](Prepared prepared) {
    const Job& job = *prepared.job;
    if (!job.problem.empty()) {
      // Its agent or model is gone since registration: an ERROR for this job alone.
      const VerdictRecord verdict = error_record(job.problem, record_for(job));
      if (!append_verdict(ledger, job, verdict)) return;
      ++summary.recorded;
      ++summary.errors;
      if (options.on_job) options.on_job(job, verdict, false);
      return;
    }
    prepared.lease = lease_job(ledger, job, options.force, lease_ttl_seconds(options));
    if (prepared.lease.outcome != ledger::LeaseGrant::Outcome::kTaken) {
      ++summary.skipped;
      if (options.on_job)
        options.on_job(job, leased_elsewhere_record(ledger, job, prepared.lease), true);
      return;
    }
    const fs::path directory = fs::path(summary.run_directory) /
                               (std::to_string(++serial) + "-" + directory_safe(job.claim_id) +
                                "-" + job.roster_label() + "-" + job.inputs_key.substr(0, 12));
    std::error_code error;
    fs::create_directory(directory, error);
    if (!error) fs::create_directory(directory / "work", error);
    if (error)
      throw InputError(directory.string() +
                       ": cannot create the job directory: " + error.message());
    auto refuse = [&](const std::string& why) {
      ProcessResult result;
      result.termination = Termination::kSpawnFailed;
      result.error = why;
      result.start_time = result.end_time = std::chrono::system_clock::now();
      refused.emplace_back(std::move(result), prepared);
    };

    std::string model_bytes;
    if (job.model_path == model_path) {
      model_bytes = models::default_model_xml();
      if (!model_written) write_scratch_file(model_path, model_bytes);
      model_written = true;
    } else {
      try {
        model_bytes = read_whole_file(job.model_path);
      } catch (const InputError& failure) {
        refuse(std::string("the model is gone since planning: ") + failure.what());
        return;
      }
    }
    const std::string model_sha256 = sha256_hex(model_bytes);
    if (model_sha256 != job.model_sha256) {
      refuse("the model " + job.model_path + " changed since planning (planned " +
             job.model_sha256.substr(0, 12) + ", found " + model_sha256.substr(0, 12) +
             "); run again to plan with it");
      return;
    }
    const std::string agent_sha256 = launch_hashes.agent_sha256(job.executable);
    if (agent_sha256 != job.agent_sha256) {
      refuse("the agent " + job.executable +
             (agent_sha256.empty()
                  ? std::string(" is gone or unreadable since planning")
                  : " changed since planning (planned " + job.agent_sha256.substr(0, 12) +
                        ", found " + agent_sha256.substr(0, 12) + ")") +
             "; run again to plan with it");
      return;
    }
    const std::string model_copy = (directory / fs::path(job.model_path).filename()).string();
    write_scratch_file(model_copy, model_bytes);
    Job handed = job;
    handed.model_path = model_copy;
    if (handed.params.contains("model")) handed.params["model"] = model_copy;
    const std::string job_text = job_document(handed).dump(2) + "\n";
    const std::string job_file = (directory / "job.json").string();
    write_scratch_file(job_file, job_text);

    ProcessSpec spec;
    spec.executable = job.executable;
    spec.arguments = {"--job", job_file};
    spec.working_directory = (directory / "work").string();
    spec.environment = sandbox::allowlisted_environment(spec.working_directory);
    spec.timeout = options.timeout;
    spec.kill_grace = options.kill_grace;
    spec.stdout_limit = options.stdout_limit;
    spec.stderr_tail_limit = options.stderr_tail_limit;
    std::unique_ptr<sandbox::Policy> policy;
    if (options.confine) {
      policy = std::make_unique<sandbox::Policy>(base_policy);
      policy->read_only = {directory.string()};
      policy->read_write = {spec.working_directory};
      spec.confinement = policy.get();
    }
    const ProcessSet::Id id = processes.start(spec);
    running.emplace(id, prepared);
    launched.emplace(id, Launched{sha256_hex(job_text)});
  };

  auto record = [&](const Prepared& prepared, const ProcessResult& result, const Launched* handed) {
    const Job& job = *prepared.job;
    VerdictRecord base = record_for(job);
    base.provenance.confinement = confinement;
    if (handed) base.provenance.job_sha256 = handed->job_sha256;
    VerdictRecord verdict =
        judge_run(judge_context(work[prepared.claim_index].claim, job), result, std::move(base));
    if (prepared.lease.decided_seq) verdict.rerun_of = *prepared.lease.decided_seq;
    const bool appended = append_verdict(ledger, job, verdict);
    ledger.ReleaseJobLease(job_key(job));
    if (!appended) {
      ++summary.skipped;
      return;
    }
    ++summary.recorded;
    if (verdict.verdict == Verdict::kError) ++summary.errors;
    if (options.on_job) {
      progress.clear();
      options.on_job(job, verdict, false);
    }
  };

  const auto tick = options.progress ? std::chrono::milliseconds(250) : std::chrono::hours(1);
  while (!pending.empty() || !running.empty()) {
    while (!summary.interrupted && !pending.empty() && running.size() < workers) {
      launch(pending.front());
      pending.pop_front();
    }
    for (auto& [result, prepared] : refused) record(prepared, result, nullptr);
    refused.clear();
    if (running.empty()) continue;
    progress.update(summary.recorded, running.size(), summary.errors, Clock::now() - started);
    for (auto& [id, result] : processes.wait(tick, stop.read_fd())) {
      const Prepared prepared = running.at(id);
      running.erase(id);
      const Launched handed = launched.at(id);
      launched.erase(id);
      record(prepared, result, &handed);
    }
    if (const int sig = stop.received(); sig != 0 && !summary.interrupted) {
      summary.interrupted = true;
      summary.signal = sig;
      // Agents killed by us measured nothing: they are not recorded, so a rerun
      // runs them again.
      processes.kill_all();
      for (const auto& [id, prepared] : running) ledger.ReleaseJobLease(job_key(*prepared.job));
      summary.not_run = running.size() + pending.size();
      running.clear();
      launched.clear();
      pending.clear();
    }
  }
  progress.clear();

  if (!options.keep_run_directory) {
    std::error_code ignored;
    fs::remove_all(summary.run_directory, ignored);
  }
  summary.elapsed = Clock::now() - started;
  return summary;
}

}  // namespace proofline::orchestrator
