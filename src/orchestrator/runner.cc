#include "orchestrator/runner.h"

#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "common/input_error.h"
#include "models/default_model.h"
#include "orchestrator/judge.h"
#include "orchestrator/process.h"
#include "orchestrator/progress_line.h"
#include "orchestrator/stop_signals.h"
#include "orchestrator/verdict_recording.h"

namespace proofline::orchestrator {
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

struct Prepared {
  const Job* job;
  std::size_t claim_index;
};

}  // namespace

// Defined in the project_commit.cc that the build generates (CMakeLists.txt).
extern const char kProjectCommit[];

const std::string& project_commit() {
  static const std::string commit = kProjectCommit;
  return commit;
}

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

VerdictRecord record_for(const Job& job) {
  VerdictRecord record;
  record.claim_hash = job.claim_hash;
  record.claim_version = job.claim_version;
  record.role = to_string(job.role);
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
  bool model_written = fs::exists(model_path);

  std::vector<CompiledClaim> compiled;
  std::deque<Prepared> pending;
  for (std::size_t c = 0; c < work.size(); ++c) {
    const Claim& claim = work[c].claim;
    compiled.push_back(compile_claim(claim));
    const PriorVerdicts priors = options.force ? PriorVerdicts{} : prior_verdicts(ledger, claim.id);
    for (const Job& job : work[c].jobs) {
      ++summary.planned;
      const auto prior = priors.find({job.claim_version, job.inputs_key});
      if (prior != priors.end() && prior->second.measured) {
        ++summary.skipped;
        if (options.on_job) options.on_job(job, skipped_record(job, prior->second), true);
        continue;
      }
      pending.push_back({&job, c});
    }
  }

  const std::size_t workers = options.jobs > 0 ? static_cast<std::size_t>(options.jobs)
                                               : std::max(1u, std::thread::hardware_concurrency());
  StopSignals stop;
  ProcessSet processes;
  std::map<ProcessSet::Id, Prepared> running;
  ProgressLine progress(options.progress, summary.planned - summary.skipped, "running");
  std::size_t serial = 0;

  auto launch = [&](const Prepared& prepared) {
    const Job& job = *prepared.job;
    if (job.model_path == model_path && !model_written) {
      write_scratch_file(model_path, models::default_model_xml());
      model_written = true;
    }
    const fs::path directory = fs::path(summary.run_directory) /
                               (std::to_string(++serial) + "-" + directory_safe(job.claim_id) +
                                "-" + job.roster_label() + "-" + job.inputs_key.substr(0, 12));
    std::error_code error;
    fs::create_directory(directory, error);
    if (error)
      throw InputError(directory.string() +
                       ": cannot create the job directory: " + error.message());
    const std::string job_file = (directory / "job.json").string();
    write_scratch_file(job_file, job_document(job).dump(2) + "\n");
    ProcessSpec spec;
    spec.executable = job.executable;
    spec.arguments = {"--job", job_file};
    spec.working_directory = directory.string();
    spec.timeout = options.timeout;
    spec.kill_grace = options.kill_grace;
    spec.stdout_limit = options.stdout_limit;
    spec.stderr_tail_limit = options.stderr_tail_limit;
    running.emplace(processes.start(spec), prepared);
  };

  auto record = [&](const Prepared& prepared, const ProcessResult& result) {
    const Job& job = *prepared.job;
    const VerdictRecord verdict = judge_run(
        judge_context(compiled[prepared.claim_index], work[prepared.claim_index].claim, job),
        result, record_for(job));
    append_verdict(ledger, job, verdict);
    ++summary.recorded;
    if (verdict.verdict == kError) ++summary.errors;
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
    progress.update(summary.recorded, running.size(), summary.errors, Clock::now() - started);
    for (auto& [id, result] : processes.wait(tick, stop.read_fd())) {
      const Prepared prepared = running.at(id);
      running.erase(id);
      record(prepared, result);
    }
    if (const int sig = stop.received(); sig != 0 && !summary.interrupted) {
      summary.interrupted = true;
      summary.signal = sig;
      // Agents killed by us measured nothing: they are not recorded, so a rerun
      // runs them again.
      processes.kill_all();
      summary.not_run = running.size() + pending.size();
      running.clear();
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
