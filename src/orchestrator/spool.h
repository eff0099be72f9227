#pragma once
// The spool directory through which Slurm jobs hand their results to the single
// writer (docs/design.md §8).
//
// Compute nodes never open the ledger: SQLite's WAL does not work on a network file
// system. A batch job runs the agent exactly as the local executor does
// (`AGENT --job JOB.json`, no shell between, a fresh working directory, a time
// limit that kills the agent's whole process group) and leaves what the agent
// printed in the spool; the submit host turns that into a verdict. Confined, an
// array task's jobs all run through one `proofline-confine --batch`
// (src/sandbox/batch_task.h), which writes each job's result in this layout itself.
//
// Layout, under the spool directory (which must be visible at the same path on the
// submit host and on every compute node):
//   proofline-batch.sh           the batch script (constant text, written by Spool)
//   jobs/KEY/job.json            the job document the agent reads
//   jobs/KEY/agent               the agent's path, NUL-terminated
//   jobs/KEY/work.SLURMID/       the agent's working directory for one attempt
//   arrays/NAME.keys             an array's manifest: task T runs the keys on lines
//                                T*P+1 .. T*P+P (P jobs per task, ArraySubmission)
//   arrays/NAME.json             the array as submitted (ArraySubmission)
//   slurm/ARRAYID_I.out          Slurm's own output of the batch script of task I
//   results/.KEY.SLURMID/        a result being written (never read)
//   jobs/KEY/launch              the confining launcher's argv, NUL-separated
//   results/KEY/                 a committed result: stdout, stderr, exit_status,
//                                start_ns, end_ns, host, slurm_job_id, timeout_ms,
//                                confinement (when the launcher ran)
//   ingested/KEY.SLURMID/        a result taken by the writer
// KEY is the job's inputs_key. A result is committed by renaming its finished
// directory to results/KEY, which is atomic and fails if one is already there, so
// the writer never sees half a result and two attempts never mix. The writer moves
// a result to ingested/ *before* it appends the verdict: a result is appended at most
// once, and a writer killed between the move and the append leaves an ingested/
// result that the next run recovers (ingested_result) when the ledger has no
// verdict for its inputs_key.

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/orchestrator/process.h"

namespace proofline::orchestrator {

/// A result a batch job left in the spool, as the local executor would have
/// reported it. `run.termination` is kExited, kSignaled (exit status 129..192 from
/// the batch shell, whose convention cannot tell "killed by signal N" from
/// "exit(128 + N)"), kTimedOut (the batch script's time limit expired) or
/// kOutputLimit (stdout longer than the limit given to read_result).
struct SpoolResult {
  std::string inputs_key;
  std::int64_t slurm_job_id = 0;
  std::string host;  // the compute node that ran the agent
  ProcessResult run;
  /// What the launcher recorded (sandbox::describe()), or "unconfined" when the
  /// agent ran without it.
  nlohmann::json confinement = "unconfined";
  /// Not empty when a file of the result vanished, or is not a regular file (a
  /// FIFO, say: it is opened without blocking), or does not parse: one line naming
  /// it. The result is then that job's ERROR; `run` is not meaningful.
  std::string damage;
};

/// One `sbatch --array` submission: task T runs inputs_keys[T * jobs_per_task] and
/// the jobs_per_task - 1 after it, one after another, each committed on its own.
struct ArraySubmission {
  std::string name;  // its Slurm job name
  std::int64_t array_job_id = 0;
  std::int64_t submitted_ns = 0;  // since the epoch: orders a key's attempts
  std::vector<std::string> inputs_keys;
  std::size_t jobs_per_task = 1;  // a record without it (older runs): 1
  /// The task that runs inputs_keys[i].
  int task_of(std::size_t i) const { return static_cast<int>(i / jobs_per_task); }
  /// How many tasks the array has.
  std::size_t task_count() const {
    return (inputs_keys.size() + jobs_per_task - 1) / jobs_per_task;
  }
};

/// Every Slurm array task one inputs_key was submitted as, oldest first (a retry
/// is a task of a later array).
struct Submission {
  std::string inputs_key;
  std::vector<std::string> slurm_job_ids;  // "ARRAYID_I", Slurm's notation
};

class Spool {
 public:
  /// Opens the spool at `directory`, creating it and its subdirectories and
  /// (re)writing the batch script. Throws InputError naming the path when it
  /// cannot. The path is made absolute: batch jobs do not share our cwd.
  explicit Spool(const std::string& directory);

  const std::string& directory() const { return directory_; }
  std::string batch_script_path() const;
  std::string job_document_path(const std::string& inputs_key) const;
  /// Where Slurm writes an array task's own stdout and stderr ("%A_%a": array job
  /// id and task index), for sbatch --output.
  std::string slurm_output_pattern() const;
  std::string slurm_output_path(std::int64_t array_job_id, int task_index) const;

  /// Writes the job document atomically (whole or absent).
  void write_job_document(const std::string& inputs_key, const nlohmann::json& document) const;

  /// Writes what an array task needs to run the job: its job document, its
  /// agent's path and, unless `launch` is empty, the confining launcher's argv that
  /// the batch script runs the agent through, each whole or absent but not flushed
  /// to disk; flush() before submitting.
  void stage_job(const std::string& inputs_key, const nlohmann::json& document,
                 const std::string& agent_path, const std::vector<std::string>& launch = {}) const;
  /// Writes an array's manifest (one key per line, task I on line I+1), unflushed,
  /// and returns its path.
  std::string write_manifest(const std::string& name, const std::vector<std::string>& keys) const;
  /// Flushes everything written to the spool's file system (syncfs): one flush per
  /// submission instead of one per file. Throws InputError when it fails.
  void flush() const;

  /// Writes the record of a submitted array atomically.
  void write_array_submission(const ArraySubmission& array) const;
  /// Every array submitted through this spool, oldest first. A record that does not
  /// parse is an InputError naming the file.
  std::vector<ArraySubmission> array_submissions() const;
  /// The tasks a key was submitted as, from array_submissions(), or nothing if it
  /// never was.
  std::optional<Submission> read_submission(const std::string& inputs_key) const;

  /// The committed result of a key, or nothing. `stdout_limit` bytes of stdout are
  /// read; a longer stdout is kOutputLimit; the last `stderr_tail_limit` bytes of
  /// stderr are kept. A committed result with a file missing, not regular (a FIFO)
  /// or unreadable has SpoolResult::damage set (a committed result is complete by
  /// construction, so that means someone edited the spool); one whose integers do
  /// not parse is an EnvironmentError naming the file.
  std::optional<SpoolResult> read_result(const std::string& inputs_key,
                                         std::size_t stdout_limit = 16u << 20,
                                         std::size_t stderr_tail_limit = 4096) const;

  /// Moves results/KEY to ingested/KEY.SLURMID and returns what it held; nothing if
  /// there was no committed result. Call it before appending the verdict.
  std::optional<SpoolResult> take_result(const std::string& inputs_key,
                                         std::size_t stdout_limit = 16u << 20,
                                         std::size_t stderr_tail_limit = 4096) const;

  /// The newest result of `inputs_key` already moved to ingested/, if any: the
  /// caller appends it only when the ledger has no verdict for the key (the
  /// previous writer died between take_result and the append).
  std::optional<SpoolResult> ingested_result(const std::string& inputs_key,
                                             std::size_t stdout_limit = 16u << 20,
                                             std::size_t stderr_tail_limit = 4096) const;

  /// Keys with a committed result, sorted.
  std::vector<std::string> committed_keys() const;

 private:
  std::string directory_;
};

}  // namespace proofline::orchestrator
