#include "orchestrator/runner.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "common/input_error.h"
#include "common/sha256.h"
#include "models/default_model.h"
#include "orchestrator/judge.h"
#include "orchestrator/process.h"

#ifndef PROOFLINE_PROJECT_COMMIT
#define PROOFLINE_PROJECT_COMMIT "unknown"
#endif

namespace proofline::orchestrator {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------
// SIGINT / SIGTERM: the handler only writes the signal number to a pipe that the
// poll loop watches (async-signal-safe), so the loop wakes at once.

int g_signal_pipe_write = -1;

extern "C" void on_stop_signal(int sig) {
  const int saved = errno;
  const unsigned char byte = static_cast<unsigned char>(sig);
  if (g_signal_pipe_write >= 0) {
    [[maybe_unused]] const ssize_t written = ::write(g_signal_pipe_write, &byte, 1);
  }
  errno = saved;
}

class StopSignals {
 public:
  StopSignals() {
    if (::pipe2(fds_, O_CLOEXEC | O_NONBLOCK) != 0)
      throw InputError(std::string("cannot create a pipe: ") + std::strerror(errno));
    g_signal_pipe_write = fds_[1];
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    ::sigaction(SIGINT, &action, &old_int_);
    ::sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
    g_signal_pipe_write = -1;
    ::close(fds_[0]);
    ::close(fds_[1]);
  }
  int read_fd() const { return fds_[0]; }
  /// The first signal received since the last call, or 0.
  int take() {
    unsigned char byte = 0;
    int sig = 0;
    while (::read(fds_[0], &byte, 1) == 1)
      if (sig == 0) sig = byte;
    return sig;
  }

 private:
  int fds_[2] = {-1, -1};
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// ---------------------------------------------------------------------------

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

struct Recorded {
  std::string verdict;
  std::uint64_t seq = 0;
};
using RecordedKeys = std::map<std::pair<int, std::string>, Recorded>;

// (claim version, inputs_key) of every recorded non-ERROR verdict of a claim.
RecordedKeys recorded_keys(ledger::Ledger& ledger, const std::string& claim_id) {
  RecordedKeys keys;
  const ledger::Status status = ledger.ForEach(
      [&](const ledger::Entry& entry) {
        if (entry.kind != ledger::EntryKind::kVerdict) return true;
        try {
          const json payload = entry.payload_json();
          const std::string verdict = payload.value("verdict", std::string(kError));
          if (verdict == kError) return true;
          keys[{payload.value("claim_version", 0), payload.value("inputs_key", "")}] =
              Recorded{verdict, entry.seq};
        } catch (const json::exception&) {
          // An unreadable payload is verify's business; it simply does not count here.
        }
        return true;
      },
      claim_id);
  if (!status.ok()) throw InputError(status.message());
  return keys;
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

class Progress {
 public:
  Progress(bool enabled, std::size_t total) : enabled_(enabled), total_(total) {}
  void update(std::size_t done, std::size_t running, std::size_t failed, Clock::duration elapsed) {
    if (!enabled_) return;
    const double seconds = std::chrono::duration<double>(elapsed).count();
    std::fprintf(stderr, "\r\033[K[%zu/%zu] %zu running, %zu failed, %.1fs elapsed", done, total_,
                 running, failed, seconds);
    std::fflush(stderr);
    shown_ = true;
  }
  void clear() {
    if (!enabled_ || !shown_) return;
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  bool enabled_;
  std::size_t total_;
  bool shown_ = false;
};

}  // namespace

const std::string& project_commit() {
  static const std::string commit = PROOFLINE_PROJECT_COMMIT;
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

  // Compile each claim's rule and refutes_if conditions once.
  struct Compiled {
    std::optional<rules::Rule> rule;
    std::map<int, rules::Condition> refutes_if;  // by skeptic roster index
  };
  std::vector<Compiled> compiled(work.size());
  std::deque<Prepared> pending;
  for (std::size_t c = 0; c < work.size(); ++c) {
    const Claim& claim = work[c].claim;
    compiled[c].rule = rules::Rule::compile(claim.rule, claim.metrics);
    std::vector<std::string> let_names;
    for (const auto& [name, text] : claim.rule.let) let_names.push_back(name);
    for (std::size_t s = 0; s < claim.skeptics.size(); ++s) {
      if (!claim.skeptics[s].refutes_if) continue;
      compiled[c].refutes_if.emplace(
          static_cast<int>(s),
          rules::Condition::compile(*claim.skeptics[s].refutes_if,
                                    "skeptics[" + std::to_string(s) + "].refutes_if", claim.metrics,
                                    let_names));
    }
    const RecordedKeys done = options.force ? RecordedKeys{} : recorded_keys(ledger, claim.id);
    for (const Job& job : work[c].jobs) {
      ++summary.planned;
      const auto recorded = done.find({job.claim_version, job.inputs_key});
      if (recorded != done.end()) {
        ++summary.skipped;
        if (options.on_job) {
          VerdictRecord record = record_for(job);
          record.verdict = recorded->second.verdict;
          record.reason = "already recorded in ledger entry " +
                          std::to_string(recorded->second.seq) + " (--force runs it again)";
          options.on_job(job, record, true);
        }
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
  Progress progress(options.progress, summary.planned - summary.skipped);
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
    const Compiled& claim = compiled[prepared.claim_index];
    JudgeContext context;
    context.rule = &*claim.rule;
    context.declared = &work[prepared.claim_index].claim.metrics;
    if (job.role == Role::kSkeptic) {
      const auto condition = claim.refutes_if.find(job.roster_index);
      if (condition != claim.refutes_if.end()) context.refutes_if = &condition->second;
    }
    VerdictRecord verdict = judge_run(context, result, record_for(job));
    ledger::NewEntry entry;
    entry.kind = ledger::EntryKind::kVerdict;
    entry.claim_id = job.claim_id;
    entry.payload = verdict;
    std::uint64_t seq = 0;
    const ledger::Status status = ledger.Append(entry, &seq);
    if (!status.ok()) throw InputError(status.message());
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
    if (const int sig = stop.take(); sig != 0 && !summary.interrupted) {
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
