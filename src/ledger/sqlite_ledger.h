#pragma once
// The Ledger of ledger.h over one SQLite file (schema.sql). Internal: callers
// use Ledger::Open.

#include <sqlite3.h>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "src/ledger/ledger.h"
#include "src/ledger/note.h"
#include "src/ledger/slot.h"
#include "src/ledger/sqlite_statement.h"
#include "src/ledger/subtrees.h"

namespace proofline::ledger::internal {

/// "PROF": PRAGMA application_id of every ledger file.
inline constexpr std::int32_t kApplicationId = 0x50524F46;
inline constexpr char kMagic[] = "proofline-ledger";

class SqliteLedger final : public Ledger {
 public:
  static Status open(const std::string& path, const Options& options,
                     std::unique_ptr<Ledger>* ledger);

  Status append(const NewEntry& entry, std::uint64_t* seq) override;
  Status append_batch(const std::vector<NewEntry>& entries,
                      std::vector<std::uint64_t>* seqs) override;
  Status get(std::uint64_t seq, Entry* entry) override;
  Status for_each(const std::function<bool(const Entry&)>& visit,
                  const std::optional<std::string>& claim_id, ClaimEntries which) override;
  Status size(std::uint64_t* size) override;
  Status current_head(TreeHead* head) override;
  Status publish_head(TreeHead* head) override;
  Status stored_heads(std::vector<TreeHead>* heads) override;
  Status inclusion_proof(std::uint64_t index, std::uint64_t tree_size,
                         std::vector<Hash>* proof) override;
  Status consistency_proof(std::uint64_t old_size, std::uint64_t new_size,
                           std::vector<Hash>* proof) override;
  Status head_at(std::uint64_t size, TreeHead* head) override;
  Status subtree_hash(int height, std::uint64_t index, Hash* hash) override;
  Status sign_checkpoint(StoredCheckpoint* checkpoint) override;
  Status stored_checkpoints(std::vector<StoredCheckpoint>* checkpoints) override;
  Status check_latest_checkpoint(StoredCheckpoint* latest) override;
  VerifyReport verify(const std::optional<TreeHead>& expected) override;
  const std::string& path() const override { return path_; }

 private:
  SqliteLedger(std::string path, const Options& options);

  Status connect(bool immutable);
  Status check_writable() const;
  Status count_schema_objects(std::int64_t* objects);
  Status create_schema_if_empty();
  /// Reads the file's schema_version into schema_version_; refuses versions
  /// this build does not read.
  Status check_schema();
  /// Rebuilds the entries table of a file of schema 2 or 3 as schema.sql's and
  /// sets schema_version 4 (migration.h, migration.cc).
  Status migrate();
  Status prepare();

  /// "PATH: WHAT: sqlite's message" with the code ledger.h's Status documents for
  /// SQLite result `rc`: CORRUPT Corruption, NOTADB and TOOBIG InvalidArgument,
  /// CONSTRAINT Conflict, everything else (FULL, IOERR_*, READONLY, PERM, CANTOPEN,
  /// BUSY, NOMEM) IoError.
  Status error(const std::string& what, int rc) const;
  Status exec(const char* sql, const std::string& what);
  /// BEGIN IMMEDIATE, retried with backoff while another process holds the lock.
  Status begin_immediate(const std::string& what);
  Status commit(const std::string& what);
  void rollback();
  /// Rolls the open transaction back when it leaves scope, so that every early return
  /// leaves the file as it was; after a COMMIT there is no transaction and it does nothing.
  struct RollbackOnExit {
    SqliteLedger* ledger;
    ~RollbackOnExit() { ledger->rollback(); }
  };

  /// Inserts one entry at `seq` inside the caller's transaction.
  Status insert_entry(std::uint64_t seq, EntryKind kind, const std::string& claim_id,
                      const std::string& time, const std::string& canonical_payload,
                      const Slot& slot, merkle::Frontier* tree);
  /// An entry ready to insert: its canonical payload and its slot.
  struct Prepared {
    const NewEntry* entry;
    std::string payload;
    Slot slot;
  };
  /// Refuses bad entries (tree heads, non-finite payloads, overlong claim ids)
  /// before any transaction; gives the canonical payloads and slots.
  Status canonicalize_batch(const std::vector<NewEntry>& entries,
                            std::vector<Prepared>* prepared) const;
  /// One append transaction: the entries, then `also` (when set) in the same
  /// transaction, then the signed checkpoint; all or nothing.
  Status append_canonical(const std::vector<Prepared>& entries, std::vector<std::uint64_t>* seqs,
                          const std::function<Status()>& also = nullptr);
  Status next_seq(std::uint64_t* seq);
  /// Reads one row of kEntryColumns; with `verify_leaf`, also that its fields hash
  /// to its stored leaf hash (CheckLeaf).
  Status read_entry_row(const Statement& row, Entry* entry, bool verify_leaf) const;
  /// The entry's fields and payload hash to its stored leaf hash, else a Corruption
  /// naming it.
  Status check_leaf(const Entry& entry) const;
  /// Verify's check of the schema itself (schema_check.cc): every table, index and
  /// trigger in sqlite_master has exactly the SQL text schema.sql creates, and no
  /// other object exists, so a constraint neutered through writable_schema is found.
  Status check_schema_text();
  /// Like CheckSchemaText, against `schema_sql` (schema.sql or schema_v2.sql).
  Status check_schema_text_of(const char* schema_sql);
  /// Runs `body` (a transaction of rows outside the log: job leases) with
  /// synchronous=NORMAL, then restores FULL. A failure to restore it is returned,
  /// and every later append first restores it again (restore_full_sync), refusing
  /// to write while it cannot: an entry is never committed without its fsync.
  Status with_relaxed_durability(const std::function<Status()>& body);
  Status restore_full_sync();
  /// Job leases share this connection and its append transaction (job_leases.cc).
  friend class SqliteJobLeases;

  // Stored subtrees and signed checkpoints (sqlite_tree.cc, sqlite_checkpoints.cc).
  Status prepare_tree();
  /// A SubtreeSource over the stored hashes; the first failure lands in *status.
  merkle::SubtreeSource subtrees(Status* status);
  /// The right edge of the first `size` entries, inside the caller's transaction.
  Status load_frontier(std::uint64_t size, merkle::Frontier* frontier);
  /// Adds a leaf to `frontier`, storing every subtree of stored height it completes.
  Status add_leaf(merkle::Frontier* frontier, const Hash& leaf);
  Status head_in_transaction(std::uint64_t size, TreeHead* head);
  /// The root of the first `size` entries, inside the caller's transaction.
  Status root_in_transaction(std::uint64_t size, Hash* root);
  /// Inside a read snapshot: the ledger holds at least `size` entries, else an
  /// InvalidArgument whose message starts "PATH: WHAT".
  Status holds_at_least(std::uint64_t size, const std::string& what);
  /// Inside an append transaction, before any insert: the checks Options::signer
  /// describes, against the tree `now` loaded from the stored subtrees.
  Status verify_before_signing(const note::Signer& signer, const merkle::Frontier& now);
  /// Checks `stored` (a stored checkpoint) under `key`, skipping the signature when
  /// its bytes are trusted_note_; its size and root columns must be the note's.
  Status check_stored_note(const StoredCheckpoint& stored, const note::Verifier& key);
  /// Rehashes entries [base, size) from their payloads onto `tree` (the verified
  /// tree of the first `base` entries), each checked against its stored leaf hash.
  Status rehash_entries(std::uint64_t size, merkle::Frontier* tree);
  /// After a COMMIT that stored a signed checkpoint: records it in
  /// Options::signer_state (a no-op without one).
  Status record_signed();
  /// Signs and stores the checkpoint of `frontier` inside the caller's transaction.
  Status store_checkpoint(const note::Signer& signer, const merkle::Frontier& frontier,
                          const std::string& time, StoredCheckpoint* stored);
  Status latest_checkpoint(std::optional<StoredCheckpoint>* latest);
  // Verify's parts for the signed tree (sqlite_checkpoints.cc, sqlite_tree.cc).
  /// Signatures verify checks besides the latest and the first checkpoint's.
  static constexpr int kSampledSignatures = 16;
  /// The stored checkpoints as verify streams them, in size order.
  struct SignedCheckpointScan {
    Statement rows;
    bool has_row = false;
    StoredCheckpoint row;        // the current row (note and time read only when its signature is)
    std::uint64_t position = 0;  // of the current row's successor in size order
    std::uint64_t count = 0;
    std::uint64_t covered = 0;      // the largest size
    std::uint64_t latest_size = 0;  // the size of the latest (largest id)
    std::int64_t latest_id = -1;
    std::int64_t first_id = -1;
    bool all_signatures = false;
    std::set<std::uint64_t> sampled;  // positions whose signatures are checked
    std::uint64_t signatures = 0;     // signatures checked so far
  };
  /// verify() over the open read transaction: fast (checkpoints in id order, the
  /// tree on a second thread, a failure only flagged) or sequential (ledger_verify.cc).
  VerifyReport verify_pass(const std::optional<TreeHead>& expected, bool fast);
  /// Starts the scan in size order, or in id order (no sort; the same order exactly
  /// when sizes never decrease with id, and otherwise a size-order error).
  Status start_checkpoint_scan(SignedCheckpointScan* scan, VerifyReport* report,
                               bool in_id_order = false);
  /// Reads the next row; checks its note and signature when it is one to check.
  Status next_checkpoint_row(SignedCheckpointScan* scan);
  /// Every checkpoint of the size `tree` has reached has its root: O(log n) once per size.
  Status check_checkpoints_at(const merkle::Frontier& tree, SignedCheckpointScan* scan);
  /// Stored subtree hashes by height, each level checked for gaps.
  Status load_stored_subtrees(std::vector<std::vector<Hash>>* by_height);
  /// After the leaves of a `size`-entry tree were checked: no stored subtree lies
  /// beyond them, and every entry is under a signed checkpoint (when the ledger has
  /// one or a log key is known).
  Status check_coverage(std::uint64_t size, const std::vector<std::vector<Hash>>& by_height,
                        const SignedCheckpointScan& scan, VerifyReport* report);
  /// The log key checkpoints are checked with: Options verifier, else the signer's.
  std::optional<note::Verifier> log_key() const;

  // Reads tied to the signed root (sqlite_read_checks.cc), with Options::check_leaves.
  /// What the entries a read returns are checked against, in the read's snapshot.
  struct ReadAnchor {
    /// False: nothing to check against (leaf checks off, or an unsigned ledger
    /// read without a log key); only the leaf hashes are checked then.
    bool checked = false;
    std::uint64_t size = 0;  // entries [0, size) lie under the signed root
    Hash root{};
    std::string name;  // how messages refer to it
  };
  /// The latest stored checkpoint, its note parsed and (under the log key, when
  /// one is known) its signature checked; a reader given a log key and a ledger
  /// without checkpoints gets an anchor of size 0, under which nothing is covered.
  Status load_read_anchor(ReadAnchor* anchor);
  /// An entry at or beyond the anchor's size is a Corruption naming it.
  Status check_covered(const Entry& entry, const ReadAnchor& anchor) const;
  /// check_covered, then an inclusion proof of the entry's (checked) leaf hash in
  /// the anchor's tree from the stored subtree hashes: O(log n).
  Status check_included(const Entry& entry, const ReadAnchor& anchor);
  /// After reading entries [0, tree.size()) in order and checking each leaf: their
  /// root is the anchor's (or, for a read that stopped early, consistent with it).
  /// `read_to_the_end`: the read saw every entry, so fewer than the anchor's size
  /// means entries were deleted.
  Status check_read_prefix(const merkle::Frontier& tree, const ReadAnchor& anchor,
                           bool read_to_the_end);
  /// The Corruption of a whole read whose leaves do not give the anchor's root,
  /// naming the entries between the older checkpoints that bracket the rewrite.
  Status locate_rewritten(const ReadAnchor& anchor);

  std::string path_;
  Options options_;
  std::unique_ptr<sqlite3, DatabaseCloser> db_;
  /// The file's schema_version: Ledger::kSchemaVersion, or 2 or 3 for an older
  /// file opened read-only.
  int schema_version_ = 0;
  Statement insert_entry_;
  Statement next_seq_;
  Statement select_entry_;
  Statement select_all_;
  Statement select_by_claim_;        // every entry of a claim (a scan)
  Statement select_claim_and_jobs_;  // ClaimEntries::kClaimAndJobs (the claim index)
  Statement select_range_;           // entries [?1, ?2), for VerifyBeforeSigning
  Statement insert_head_;
  Statement select_heads_;
  Statement select_leaf_;
  Statement select_leaf_range_;
  Statement select_node_;
  Statement insert_node_;
  Statement insert_checkpoint_;
  Statement select_checkpoints_;
  Statement select_last_checkpoint_;
  /// The text of a checkpoint note known to verify under options_.signer (this
  /// object signed or checked it): CheckSignedUpTo checks the signature of a stored
  /// note only when its bytes differ from these.
  std::string trusted_note_;
  /// The latest checkpoint note a read checked under log_key() (load_read_anchor).
  std::string read_trusted_note_;
  /// False while a lease transaction has lowered synchronous to NORMAL and it was
  /// not yet restored to FULL.
  bool synchronous_full_ = true;
  /// The checkpoint the transaction now ending stored, for RecordSigned.
  std::string stored_note_;
};

}  // namespace proofline::ledger::internal
