#include "src/orchestrator/runner.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "src/build_info/build_info.h"
#include "src/common/error.h"
#include "src/common/host_name.h"
#include "src/orchestrator/local_executor.h"
#include "src/orchestrator/run_loop.h"

namespace proofline::orchestrator {

using claims::Job;
using claims::VerdictRecord;

namespace {

namespace fs = std::filesystem;

// Removes `path` and everything beneath it, whatever modes an agent left: each
// directory is made searchable and writable by its owner (the caller, for a tree it
// or its unconfined agents made) before it is emptied. Links are removed, never
// followed. Returns false when something is left.
bool remove_tree(const std::string& path) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) return errno == ENOENT;
  if (S_ISDIR(info.st_mode)) {
    ::chmod(path.c_str(), 0700);
    std::error_code error;
    std::vector<std::string> children;
    for (fs::directory_iterator it(path, error), end; !error && it != end; it.increment(error))
      children.push_back(it->path().string());
    for (const std::string& child : children) remove_tree(child);
    return ::rmdir(path.c_str()) == 0 || errno == ENOENT;
  }
  return ::unlink(path.c_str()) == 0 || errno == ENOENT;
}

}  // namespace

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
    throw_os_error(base + ": cannot create a run directory", errno);
  return pattern;
}

std::vector<std::string> ledger_protected_paths(const std::string& ledger_path) {
  std::error_code error;
  // The path as given and, when it is a link, the file it names: SQLite puts the
  // -wal and -shm beside the real file.
  std::vector<fs::path> ledgers = {fs::absolute(ledger_path, error)};
  const fs::path real = fs::weakly_canonical(ledgers.front(), error);
  if (!error && real != ledgers.front()) ledgers.push_back(real);
  std::vector<std::string> paths;
  for (const fs::path& ledger : ledgers) {
    paths.push_back(ledger.string());
    for (const char* suffix : {"-wal", "-shm", "-journal"})
      paths.push_back(ledger.string() + suffix);
    const std::string name = ledger.filename().string();
    for (fs::directory_iterator it(ledger.parent_path(), error), end; !error && it != end;
         it.increment(error)) {
      const std::string entry = it->path().filename().string();
      if (entry.size() > name.size() && entry.compare(0, name.size(), name) == 0)
        paths.push_back(it->path().string());
    }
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
  const std::string run_directory =
      options.run_directory.empty() ? make_run_directory("") : options.run_directory;
  RunSummary summary;
  {
    LocalExecutor executor(options, run_directory);
    summary = run_claims(work, ledger, executor, options);
  }
  summary.run_directory = run_directory;
  if (!options.keep_run_directory) remove_tree(run_directory);
  return summary;
}

std::size_t agents_at_once(const RunOptions& options) {
  if (options.jobs > 0) return static_cast<std::size_t>(options.jobs);
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace proofline::orchestrator
