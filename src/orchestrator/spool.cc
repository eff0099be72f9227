#include "src/orchestrator/spool.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "src/common/atomic_file.h"
#include "src/common/error.h"
#include "src/common/json_file.h"

namespace proofline::orchestrator {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The batch script. It takes its inputs as arguments (sbatch passes them through
// argv), so no path or key is ever interpolated into shell text. It leaves the
// agent's outcome in a staging directory and commits it with one rename; an
// attempt killed by scancel (SIGTERM) commits nothing, so the writer judges it
// from Slurm's job state instead of from a half-finished run.
constexpr const char* kBatchScript = R"SCRIPT(#!/bin/bash
# Written by proofline (src/orchestrator/spool.cc) at every Slurm run; do not edit.
# Usage: proofline-batch.sh SPOOL INPUTS_KEY AGENT TIMEOUT_MS KILL_GRACE_MS
#        proofline-batch.sh SPOOL --array MANIFEST TIMEOUT_MS KILL_GRACE_MS [PER_TASK]
# (an array task runs the PER_TASK (default 1) keys on lines T*PER_TASK + 1 ... of
# MANIFEST, T being SLURM_ARRAY_TASK_ID, one after another; AGENT is the
# NUL-terminated path in SPOOL/jobs/INPUTS_KEY/agent; when the jobs are confined,
# the launcher does all of what follows for each of them: proofline-confine --batch).
# Runs AGENT --job WORK/job.json in a fresh working directory WORK that holds a copy
# of SPOOL/jobs/KEY/job.json (the local executor's layout), stdin from /dev/null,
# through the confining launcher when SPOOL/jobs/KEY/launch names one (its argv,
# NUL-separated: proofline-confine and its options; it records the confinement that
# ran in the result's "confinement"),
# under a wall-clock limit (TIMEOUT_MS, 0 = none: SIGTERM to the agent's process
# group, SIGKILL KILL_GRACE_MS later), then commits its stdout, stderr and exit
# status as SPOOL/results/KEY with a single rename: each job of a task separately.
set -u
id=${SLURM_JOB_ID:?proofline-batch.sh runs under sbatch}
cancelled=0
trap 'cancelled=1' TERM INT HUP
seconds() { printf '%d.%03d' $(($1 / 1000)) $(($1 % 1000)); }

# run_one KEY AGENT: runs one job and commits its result; 143 when signalled.
run_one() {
  local key=$1 agent=$2
  local staging=$spool/results/.$key.$id
  local work=$spool/jobs/$key/work.$id
  rm -rf "$staging" "$work"
  mkdir -p "$staging" "$work" || return 1
  cp "$spool/jobs/$key/job.json" "$work/job.json" || return 1
  local launch=() run=()
  if [ -f "$spool/jobs/$key/launch" ]; then
    mapfile -d '' -t launch <"$spool/jobs/$key/launch" || return 1
  fi
  if [ ${#launch[@]} -gt 0 ]; then
    run=("${launch[@]}" --record "$staging/confinement" -- "$agent" --job "$work/job.json")
  else
    run=("$agent" --job "$work/job.json")
  fi
  printf '%s\n' "$id" >"$staging/slurm_job_id"
  hostname >"$staging/host"
  printf '%s\n' "$timeout_ms" >"$staging/timeout_ms"
  date +%s%N >"$staging/start_ns"
  if [ "$timeout_ms" -gt 0 ]; then
    (cd "$work" && exec timeout --kill-after="$(seconds "$grace_ms")" "$(seconds "$timeout_ms")" \
      "${run[@]}" </dev/null >"$staging/stdout" 2>"$staging/stderr")
  else
    (cd "$work" && exec "${run[@]}" </dev/null >"$staging/stdout" 2>"$staging/stderr")
  fi
  local status=$?
  date +%s%N >"$staging/end_ns"
  if [ "$cancelled" -ne 0 ]; then
    rm -rf "$staging"
    echo "proofline-batch.sh: job $id was signalled; no result committed for $key" >&2
    return 143
  fi
  printf '%s\n' "$status" >"$staging/exit_status"
  sync "$staging"/* 2>/dev/null
  if ! mv -T "$staging" "$spool/results/$key" 2>/dev/null; then
    rm -rf "$staging"
    echo "proofline-batch.sh: $spool/results/$key already holds a result; this one is dropped" >&2
  fi
  return 0
}

if [ "$2" = --array ]; then
  spool=$1 manifest=$3 timeout_ms=$4 grace_ms=$5 per_task=${6:-1}
  task=${SLURM_ARRAY_TASK_ID:?proofline-batch.sh --array runs as an array task}
  first=$((task * per_task + 1))
  last=$((first + per_task - 1))
  total=$(wc -l <"$manifest")
  [ "$last" -le "$total" ] || last=$total
  [ "$last" -ge "$first" ] || last=$first  # beyond the manifest: said below
  # Confined: one launcher runs the task's jobs, each confined, timed and committed
  # on its own (proofline-confine --batch), with what every job's views share built
  # once for the task.
  key=$(sed -n "${first}p" "$manifest")
  launcher=
  case $key in
    '' | *[!0-9a-f]*) ;;
    *) [ -f "$spool/jobs/$key/launch" ] && { IFS= read -r -d '' launcher <"$spool/jobs/$key/launch" || true; } ;;
  esac
  if [ -n "$launcher" ]; then
    "$launcher" --batch "$spool" "$manifest" "$first" "$last" "$timeout_ms" "$grace_ms" </dev/null
    status=$?
    [ "$cancelled" -ne 0 ] && exit 143
    exit $status
  fi
  for ((line = first; line <= last; line++)); do
    key=$(sed -n "${line}p" "$manifest")
    case $key in
      '' | *[!0-9a-f]*)
        echo "proofline-batch.sh: $manifest: line $line: expected an inputs_key, found '$key'" >&2
        exit 1 ;;
    esac
    agent=
    IFS= read -r -d '' agent <"$spool/jobs/$key/agent" || [ -n "$agent" ] || exit 1
    run_one "$key" "$agent"
    [ $? -eq 143 ] && exit 143
  done
else
  spool=$1 timeout_ms=$4 grace_ms=$5
  run_one "$2" "$3"
  status=$?
  [ $status -eq 143 ] && exit 143
  [ $status -eq 0 ] || exit 1
fi
exit 0
)SCRIPT";

std::string absolute_path(const std::string& path) {
  std::error_code error;
  const fs::path absolute = fs::absolute(path, error);
  if (error) throw_os_error(path + ": cannot make the spool path absolute", error.value());
  fs::path normal = absolute.lexically_normal();
  if (!normal.has_filename() && normal.has_parent_path()) normal = normal.parent_path();  // "a/"
  return normal.string();
}

void make_directory(const std::string& path) {
  std::error_code error;
  fs::create_directories(path, error);
  if (error) throw_os_error(path + ": cannot create the spool directory", error.value());
}

// A file of a result, opened without blocking and only if it is a regular file: a
// FIFO or a device put there would otherwise hang the run, and a file that vanished
// is this result's damage, not the run's. Throws SpoolDamage naming the file.
class SpoolDamage : public EnvironmentError {
 public:
  using EnvironmentError::EnvironmentError;
};

int open_result_file(const std::string& path, struct stat* info) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0)
    throw SpoolDamage(path + ": cannot open: " + std::strerror(errno) +
                      (errno == ENOENT ? " (it vanished from the committed result)" : ""));
  if (::fstat(fd, info) != 0 || !S_ISREG(info->st_mode)) {
    ::close(fd);
    throw SpoolDamage(path + ": expected a regular file, found " +
                      (S_ISFIFO(info->st_mode)   ? "a FIFO"
                       : S_ISSOCK(info->st_mode) ? "a socket"
                       : S_ISDIR(info->st_mode)  ? "a directory"
                                                 : "a special file"));
  }
  return fd;
}

// `limit` bytes from `offset` of a regular result file.
std::string read_result_bytes(const std::string& path, std::size_t limit, bool from_end,
                              bool* longer = nullptr) {
  struct stat info {};
  const int fd = open_result_file(path, &info);
  const auto size = static_cast<std::size_t>(info.st_size);
  const std::size_t offset = from_end && size > limit ? size - limit : 0;
  std::string text(std::min(size - offset, limit + 1), '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n =
        ::pread(fd, text.data() + done, text.size() - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(done);
  if (longer != nullptr) *longer = text.size() > limit;
  if (text.size() > limit) text.resize(limit);
  return text;
}

std::string read_result_text(const std::string& path) {
  return read_result_bytes(path, 1 << 20, false);
}

// Reads a one-line integer file of a committed result.
std::int64_t read_integer(const std::string& path) {
  const std::string text = read_result_text(path);
  std::size_t used = 0;
  std::int64_t value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const bool rest_is_space =
      used > 0 && text.find_first_not_of(" \t\r\n", used) == std::string::npos;
  if (!rest_is_space) {
    // The spool is written by the batch jobs, not by the user: a damaged file there
    // is the environment's failure.
    throw EnvironmentError(path + ": expected an integer, found '" + text.substr(0, 40) + "'");
  }
  return value;
}

std::string read_line(const std::string& path) {
  std::string text = read_result_text(path);
  text.erase(text.find_last_not_of(" \t\r\n") + 1);
  return text;
}

// At most `limit` bytes from the start of the file, and whether there were more.
std::string read_head(const std::string& path, std::size_t limit, bool* longer) {
  return read_result_bytes(path, limit, false, longer);
}

std::string read_tail(const std::string& path, std::size_t limit) {
  return read_result_bytes(path, limit, true);
}

std::chrono::system_clock::time_point from_epoch_ns(std::int64_t ns) {
  return std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(
          std::chrono::nanoseconds(ns)));
}

// The outcome as the local executor would classify it. The batch shell reports a
// signal as 128 + N; coreutils timeout exits 124 after its SIGTERM and 137 after
// its SIGKILL, which only counts as a timeout if the limit had indeed elapsed.
ProcessResult process_result(const std::string& dir, std::size_t stdout_limit,
                             std::size_t stderr_tail_limit) {
  ProcessResult run;
  const std::int64_t status = read_integer(dir + "/exit_status");
  const std::int64_t start_ns = read_integer(dir + "/start_ns");
  const std::int64_t end_ns = read_integer(dir + "/end_ns");
  const std::int64_t timeout_ms = read_integer(dir + "/timeout_ms");
  run.start_time = from_epoch_ns(start_ns);
  run.end_time = from_epoch_ns(end_ns);
  run.wall_time = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::nanoseconds(end_ns - start_ns));
  run.timeout = std::chrono::milliseconds(timeout_ms);
  run.stdout_limit = stdout_limit;

  bool longer = false;
  run.stdout_text = read_head(dir + "/stdout", stdout_limit, &longer);
  run.stderr_tail = read_tail(dir + "/stderr", stderr_tail_limit);

  const bool limit_elapsed =
      timeout_ms > 0 && (end_ns - start_ns) >= timeout_ms * std::int64_t{1000000};
  if (limit_elapsed && (status == 124 || status == 128 + SIGKILL)) {
    run.termination = Termination::kTimedOut;
    run.signal = status == 124 ? SIGTERM : SIGKILL;
  } else if (status > 128 && status <= 128 + 64) {
    run.termination = Termination::kSignaled;
    run.signal = static_cast<int>(status - 128);
  } else {
    run.termination = Termination::kExited;
    run.exit_code = static_cast<int>(status);
  }
  if (longer) run.termination = Termination::kOutputLimit;
  return run;
}

SpoolResult read_spool_result(const std::string& dir, const std::string& inputs_key,
                              std::size_t stdout_limit, std::size_t stderr_tail_limit) {
  SpoolResult result;
  result.inputs_key = inputs_key;
  result.slurm_job_id = read_integer(dir + "/slurm_job_id");
  result.host = read_line(dir + "/host");
  result.run = process_result(dir, stdout_limit, stderr_tail_limit);
  // The launcher's record of the confinement that ran; none: the agent ran bare.
  struct stat info {};
  if (::lstat((dir + "/confinement").c_str(), &info) == 0) {
    try {
      result.confinement = json::parse(read_result_text(dir + "/confinement"));
    } catch (const json::exception& error) {
      throw SpoolDamage(dir + "/confinement: expected JSON: " + error.what());
    }
  }
  return result;
}

// A damaged result is that job's outcome (SpoolResult::damage), never the run's end.
SpoolResult spool_result(const std::string& dir, const std::string& inputs_key,
                         std::size_t stdout_limit, std::size_t stderr_tail_limit) {
  try {
    return read_spool_result(dir, inputs_key, stdout_limit, stderr_tail_limit);
  } catch (const SpoolDamage& damage) {
    SpoolResult result;
    result.inputs_key = inputs_key;
    result.damage = damage.what();
    return result;
  }
}

// Whole or absent (a rename), but not flushed: Spool::flush() flushes many at once.
void write_unflushed(const std::string& path, const std::string& contents) {
  const std::string staging = path + ".tmp";
  {
    std::ofstream out(staging, std::ios::binary | std::ios::trunc);
    out << contents;
    out.close();
    if (!out) throw_os_error(staging + ": cannot write", errno);
  }
  if (::rename(staging.c_str(), path.c_str()) != 0) throw_os_error(path + ": cannot write", errno);
}

bool is_directory(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

}  // namespace

Spool::Spool(const std::string& directory) : directory_(absolute_path(directory)) {
  for (const char* sub : {"", "/jobs", "/results", "/ingested", "/slurm", "/arrays"}) {
    make_directory(directory_ + sub);
  }
  write_file_atomically(batch_script_path(), kBatchScript);
  if (::chmod(batch_script_path().c_str(), 0755) != 0) {
    throw_os_error(batch_script_path() + ": cannot make it executable", errno);
  }
}

std::string Spool::batch_script_path() const { return directory_ + "/proofline-batch.sh"; }

std::string Spool::job_document_path(const std::string& inputs_key) const {
  return directory_ + "/jobs/" + inputs_key + "/job.json";
}

std::string Spool::slurm_output_pattern() const { return directory_ + "/slurm/%A_%a.out"; }

std::string Spool::slurm_output_path(std::int64_t array_job_id, int task_index) const {
  return directory_ + "/slurm/" + std::to_string(array_job_id) + "_" + std::to_string(task_index) +
         ".out";
}

void Spool::write_job_document(const std::string& inputs_key, const json& document) const {
  make_directory(directory_ + "/jobs/" + inputs_key);
  write_file_atomically(job_document_path(inputs_key), document.dump(2) + "\n");
}

void Spool::stage_job(const std::string& inputs_key, const json& document,
                      const std::string& agent_path, const std::vector<std::string>& launch) const {
  make_directory(directory_ + "/jobs/" + inputs_key);
  write_unflushed(job_document_path(inputs_key), document.dump(2) + "\n");
  write_unflushed(directory_ + "/jobs/" + inputs_key + "/agent", agent_path + std::string(1, '\0'));
  const std::string launch_path = directory_ + "/jobs/" + inputs_key + "/launch";
  if (launch.empty()) {
    ::unlink(launch_path.c_str());
    return;
  }
  std::string text;
  for (const std::string& arg : launch) text += arg + std::string(1, '\0');
  write_unflushed(launch_path, text);
}

std::string Spool::write_manifest(const std::string& name,
                                  const std::vector<std::string>& keys) const {
  std::string text;
  for (const std::string& key : keys) text += key + "\n";
  const std::string path = directory_ + "/arrays/" + name + ".keys";
  write_unflushed(path, text);
  return path;
}

void Spool::flush() const {
  const int fd = ::open(directory_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::syncfs(fd) == 0;
  const int error = errno;
  if (fd >= 0) ::close(fd);
  if (!synced) throw_os_error(directory_ + ": cannot flush the spool", error);
}

void Spool::write_array_submission(const ArraySubmission& array) const {
  const json document = {{"name", array.name},
                         {"array_job_id", array.array_job_id},
                         {"jobs_per_task", array.jobs_per_task},
                         {"submitted_ns", array.submitted_ns},
                         {"inputs_keys", array.inputs_keys}};
  write_file_atomically(directory_ + "/arrays/" + array.name + ".json", document.dump() + "\n");
}

std::vector<ArraySubmission> Spool::array_submissions() const {
  std::vector<ArraySubmission> arrays;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_ + "/arrays")) {
    if (entry.path().extension() != ".json") continue;
    const std::string path = entry.path().string();
    const json document = read_json_file(path);
    ArraySubmission array;
    try {
      array.name = document.at("name").get<std::string>();
      array.array_job_id = document.at("array_job_id").get<std::int64_t>();
      array.submitted_ns = document.at("submitted_ns").get<std::int64_t>();
      array.inputs_keys = document.at("inputs_keys").get<std::vector<std::string>>();
      array.jobs_per_task = document.value("jobs_per_task", std::size_t{1});
    } catch (const json::exception& error) {
      throw EnvironmentError(
          path + ": expected {name, array_job_id, submitted_ns, inputs_keys}: " + error.what());
    }
    if (array.jobs_per_task == 0)
      throw EnvironmentError(path + ": expected jobs_per_task >= 1, found 0");
    arrays.push_back(std::move(array));
  }
  std::sort(arrays.begin(), arrays.end(), [](const ArraySubmission& a, const ArraySubmission& b) {
    return std::tie(a.submitted_ns, a.array_job_id) < std::tie(b.submitted_ns, b.array_job_id);
  });
  return arrays;
}

std::optional<Submission> Spool::read_submission(const std::string& inputs_key) const {
  Submission submission{inputs_key, {}};
  for (const ArraySubmission& array : array_submissions()) {
    for (std::size_t i = 0; i < array.inputs_keys.size(); ++i) {
      if (array.inputs_keys[i] == inputs_key)
        submission.slurm_job_ids.push_back(std::to_string(array.array_job_id) + "_" +
                                           std::to_string(array.task_of(i)));
    }
  }
  if (submission.slurm_job_ids.empty()) return std::nullopt;
  return submission;
}

std::optional<SpoolResult> Spool::read_result(const std::string& inputs_key,
                                              std::size_t stdout_limit,
                                              std::size_t stderr_tail_limit) const {
  const std::string dir = directory_ + "/results/" + inputs_key;
  if (!is_directory(dir)) return std::nullopt;
  return spool_result(dir, inputs_key, stdout_limit, stderr_tail_limit);
}

std::optional<SpoolResult> Spool::take_result(const std::string& inputs_key,
                                              std::size_t stdout_limit,
                                              std::size_t stderr_tail_limit) const {
  const std::string dir = directory_ + "/results/" + inputs_key;
  if (!is_directory(dir)) return std::nullopt;
  std::int64_t slurm_job_id = 0;  // unknown: the damage is reported by spool_result
  try {
    slurm_job_id = read_integer(dir + "/slurm_job_id");
  } catch (const SpoolDamage&) {
  }
  const std::string target =
      directory_ + "/ingested/" + inputs_key + "." + std::to_string(slurm_job_id);
  if (::rename(dir.c_str(), target.c_str()) != 0) {
    throw_os_error(dir + ": cannot move the result to " + target, errno);
  }
  return spool_result(target, inputs_key, stdout_limit, stderr_tail_limit);
}

std::optional<SpoolResult> Spool::ingested_result(const std::string& inputs_key,
                                                  std::size_t stdout_limit,
                                                  std::size_t stderr_tail_limit) const {
  std::optional<SpoolResult> newest;
  const std::string prefix = inputs_key + ".";
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_ + "/ingested")) {
    const std::string name = entry.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0 || !entry.is_directory()) continue;
    SpoolResult result =
        spool_result(entry.path().string(), inputs_key, stdout_limit, stderr_tail_limit);
    if (!newest || result.run.end_time > newest->run.end_time) newest = std::move(result);
  }
  return newest;
}

std::vector<std::string> Spool::committed_keys() const {
  std::vector<std::string> keys;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_ + "/results")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.' || !entry.is_directory()) continue;
    keys.push_back(name);
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace proofline::orchestrator
