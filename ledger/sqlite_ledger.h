#pragma once
// The Ledger of ledger.h over one SQLite file (schema.sql). Internal: callers
// use Ledger::Open.

#include <sqlite3.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ledger/ledger.h"
#include "ledger/sqlite_statement.h"

namespace proofline::ledger::internal {

/// "PROF": PRAGMA application_id of every ledger file.
inline constexpr std::int32_t kApplicationId = 0x50524F46;
inline constexpr char kMagic[] = "proofline-ledger";

class SqliteLedger final : public Ledger {
 public:
  static Status Open(const std::string& path, const Options& options,
                     std::unique_ptr<Ledger>* ledger);

  Status Append(const NewEntry& entry, std::uint64_t* seq) override;
  Status AppendBatch(const std::vector<NewEntry>& entries,
                     std::vector<std::uint64_t>* seqs) override;
  Status Get(std::uint64_t seq, Entry* entry) override;
  Status ForEach(const std::function<bool(const Entry&)>& visit,
                 const std::optional<std::string>& claim_id) override;
  Status Size(std::uint64_t* size) override;
  Status CurrentHead(TreeHead* head) override;
  Status PublishHead(TreeHead* head) override;
  Status StoredHeads(std::vector<TreeHead>* heads) override;
  Status InclusionProof(std::uint64_t index, std::uint64_t tree_size,
                        std::vector<Hash>* proof) override;
  Status ConsistencyProof(std::uint64_t old_size, std::uint64_t new_size,
                          std::vector<Hash>* proof) override;
  VerifyReport Verify(const std::optional<TreeHead>& expected) override;
  Status TakeJobLease(const JobKey& job, const LeaseRequest& request, LeaseGrant* grant) override;
  Status ReleaseJobLease(const JobKey& job) override;
  const std::string& path() const override { return path_; }

 private:
  SqliteLedger(std::string path, const Options& options);

  Status Connect(bool immutable);
  Status CheckWritable() const;
  Status CountSchemaObjects(std::int64_t* objects);
  Status CreateSchemaIfEmpty();
  Status CheckSchema();
  Status Prepare();

  /// "PATH: WHAT: sqlite's message", as Corruption for damaged files, else IoError.
  Status Error(const std::string& what, int rc) const;
  Status Exec(const char* sql, const std::string& what);
  /// BEGIN IMMEDIATE, retried with backoff while another process holds the lock.
  Status BeginImmediate(const std::string& what);
  Status Commit(const std::string& what);
  void Rollback();

  /// Inserts one entry at `seq` inside the caller's transaction.
  Status InsertEntry(std::uint64_t seq, EntryKind kind, const std::string& claim_id,
                     const std::string& time, const std::string& canonical_payload);
  Status AppendCanonical(const std::vector<const NewEntry*>& entries,
                         const std::vector<std::string>& payloads,
                         std::vector<std::uint64_t>* seqs);
  Status NextSeq(std::uint64_t* seq);
  /// Calls `visit` with the leaf hashes of entries 0, 1, ... (at most `limit`),
  /// checking that their sequence numbers have no gaps.
  Status StreamLeafHashes(std::uint64_t limit, const std::function<void(const Hash&)>& visit,
                          std::uint64_t* count);
  Status ReadEntryRow(const Statement& row, Entry* entry) const;
  /// Verify's check of the schema itself (schema_check.cc): every table, index and
  /// trigger in sqlite_master has exactly the SQL text schema.sql creates, and no
  /// other object exists, so a constraint neutered through writable_schema is found.
  Status CheckSchemaText();
  /// Lowers synchronous to NORMAL for the lifetime of a lease transaction (job_leases.cc).
  class LeaseDurability;

  std::string path_;
  Options options_;
  std::unique_ptr<sqlite3, DatabaseCloser> db_;
  Statement insert_entry_;
  Statement next_seq_;
  Statement select_entry_;
  Statement select_all_;
  Statement select_by_claim_;
  Statement select_leaves_;
  Statement insert_head_;
  Statement select_heads_;
};

}  // namespace proofline::ledger::internal
