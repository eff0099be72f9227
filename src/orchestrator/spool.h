#pragma once
// The spool directory through which Slurm jobs hand their results to the single
// writer (DESIGN §8).
//
// Compute nodes never open the ledger: SQLite's WAL does not work on a network file
// system. A batch job runs the agent exactly as the local executor does
// (`AGENT --job JOB.json`, no shell between, a fresh working directory, a time
// limit that kills the agent's whole process group) and leaves what the agent
// printed in the spool; the submit host turns that into a verdict.
//
// Layout, under the spool directory (which must be visible at the same path on the
// submit host and on every compute node):
//   proofline-batch.sh           the batch script (constant text, written by Spool)
//   jobs/KEY/job.json            the job document the agent reads
//   jobs/KEY/submission.json     the Slurm job ids this inputs_key was submitted as
//   jobs/KEY/work.SLURMID/       the agent's working directory for one attempt
//   slurm/SLURMID.out            Slurm's own output of the batch script
//   results/.KEY.SLURMID/        a result being written (never read)
//   results/KEY/                 a committed result: stdout, stderr, exit_status,
//                                start_ns, end_ns, host, slurm_job_id, timeout_ms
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

#include "orchestrator/process.h"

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
};

/// What the submit host remembers about one inputs_key's Slurm jobs.
struct Submission {
  std::string inputs_key;
  std::string claim_id;
  /// Every Slurm job submitted for this key, oldest first (retries append).
  std::vector<std::int64_t> slurm_job_ids;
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
  /// Where Slurm writes the batch script's own stdout and stderr ("%j" = job id),
  /// for sbatch --output.
  std::string slurm_output_pattern() const;
  std::string slurm_output_path(std::int64_t slurm_job_id) const;

  /// Writes the job document atomically (whole or absent).
  void write_job_document(const std::string& inputs_key, const nlohmann::json& document) const;

  /// The submission record of a key, or nothing if it was never submitted. A
  /// record that does not parse is an InputError naming the file.
  std::optional<Submission> read_submission(const std::string& inputs_key) const;
  /// Writes the record atomically.
  void write_submission(const Submission& submission) const;

  /// The committed result of a key, or nothing. `stdout_limit` bytes of stdout are
  /// read; a longer stdout is kOutputLimit; the last `stderr_tail_limit` bytes of
  /// stderr are kept. A committed result with a missing or malformed file is an
  /// InputError naming it (a committed result is complete by construction, so
  /// that means someone edited the spool).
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
