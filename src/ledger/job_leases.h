#pragma once
// Job leases (schema.sql, table job_leases): the lock that keeps concurrent runs on
// one ledger from launching the same job twice. A lease is a lock, not a record:
// its rows are mutable and outside the Merkle log.
//
// JobLeases works on the connection of the Ledger it was opened from, so that a
// job's verdict and the release of its lease are one transaction. Like a Ledger it
// is not thread-safe; the Ledger must outlive it. Errors are values (ledger.h,
// Status) naming the file and the job.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/ledger/ledger.h"

namespace proofline::ledger {

/// One job of a run: a claim version and the job's inputs_key (verdict payloads
/// carry the same three fields).
struct JobKey {
  std::string claim_id;
  int claim_version = 1;
  std::string inputs_key;
};

/// A job's verdict entry, for JobLeases::append_verdicts_releasing.
struct JobVerdict {
  JobKey job;
  NewEntry verdict;
};

struct LeaseRequest {
  /// How long the lease holds if its holder is on another host (or its liveness
  /// cannot be told); on this host a holder that has exited loses it at once.
  std::int64_t ttl_seconds = 3600;
  /// The unique-key prefix every decisive verdict of the job carries, whatever its
  /// rerun (the writer's: claims::decisive_key_prefix): an entry of the job's
  /// claim whose key starts with it decides the job. Empty: no entry does.
  std::string decided_key_prefix;
  /// Grant the lease even when a decisive verdict is recorded (--force).
  bool even_if_decided = false;
};

struct LeaseGrant {
  enum class Outcome {
    kTaken,    // this process holds the lease now: run the job
    kHeld,     // a live process holds it: skip the job in this run
    kDecided,  // a decisive verdict is recorded (and even_if_decided is false)
  };
  Outcome outcome = Outcome::kTaken;
  /// The latest decisive verdict of the job, if any (for kDecided and for a forced
  /// kTaken: the entry a rerun repeats).
  std::optional<std::uint64_t> decided_seq;
  /// For kHeld: "pid 123 on host h".
  std::string holder;
};

class JobLeases {
 public:
  /// The leases of `ledger`'s file, on its connection. `ledger` must come from
  /// Ledger::open, for writing (else InvalidArgument), and outlive *leases.
  static Status open(Ledger& ledger, std::unique_ptr<JobLeases>* leases);

  virtual ~JobLeases() = default;

  /// Takes the lease on one job before it is launched, in one BEGIN IMMEDIATE
  /// transaction: is a decisive verdict recorded (request.decided_key_prefix, an
  /// O(log n) range of the claim index), does a live process hold the job, and
  /// if neither, the lease is this process's.
  virtual Status take(const JobKey& job, const LeaseRequest& request, LeaseGrant* grant) = 0;
  /// take() for several jobs in ONE transaction (a run leasing its next jobs ahead):
  /// (*grants)[i] is what take(jobs[i], requests[i]) would have granted, in order. All
  /// or nothing: on any error no lease is taken. `requests` is as long as `jobs`.
  virtual Status take_many(const std::vector<JobKey>& jobs,
                           const std::vector<LeaseRequest>& requests,
                           std::vector<LeaseGrant>* grants) = 0;
  /// Gives back a lease this process holds (after the verdict is appended, or when
  /// the job is abandoned). Releasing a lease not held is not an error.
  virtual Status release(const JobKey& job) = 0;
  /// The end of a job in one transaction: appends `verdict` as Ledger::append does
  /// (with the signed checkpoint when a signer is set) and gives back this
  /// process's lease on `job`, with one BEGIN IMMEDIATE ... COMMIT and one fsync,
  /// where append then release take two transactions. `verdict` must be a verdict
  /// entry of the job: its claim_id, payload.claim_version (an integer) and
  /// payload.inputs_key are the job's, else InvalidArgument. All or nothing: on
  /// any error (a Conflict included: its unique key is taken) neither the entry
  /// nor the release is written and the lease is still held; the caller then
  /// calls release() if it abandons the job.
  virtual Status append_verdict_releasing(const JobKey& job, const NewEntry& verdict,
                                          std::uint64_t* seq) = 0;
  /// Group commit: the verdicts of several jobs that finished together, appended
  /// and their leases released in ONE transaction with one signed checkpoint and
  /// one fsync, committed (durable) before it returns, so that none of them is
  /// reported as recorded before all are on disk. Each verdict is checked as
  /// append_verdict_releasing checks it; all or nothing as it is (on any error, a
  /// Conflict included, nothing is written and every lease is still held).
  /// *seqs gets the entries' seqs in the order given.
  virtual Status append_verdicts_releasing(const std::vector<JobVerdict>& verdicts,
                                           std::vector<std::uint64_t>* seqs) = 0;
};

}  // namespace proofline::ledger
