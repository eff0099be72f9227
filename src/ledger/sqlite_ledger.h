#pragma once
// The Ledger of ledger.h over one SQLite file (schema.sql): the log (append and
// read, sqlite_ledger.cc), its stored subtrees (sqlite_tree.cc), signed checkpoints
// (sqlite_checkpoints.cc), reads checked against the signed root
// (sqlite_read_checks.cc) and verification (ledger_verify.cc), over one Connection
// (sqlite_connection.h). The migration of older files (migration.h), the schema
// check (schema_check.h) and job leases (job_leases.h) are their own parts on the
// same connection. Internal: callers use Ledger::open.

#include <sqlite3.h>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "src/ledger/claims_map.h"
#include "src/ledger/claims_map_store.h"
#include "src/ledger/ledger.h"
#include "src/ledger/note.h"
#include "src/ledger/slot.h"
#include "src/ledger/sqlite_connection.h"
#include "src/ledger/sqlite_statement.h"
#include "src/ledger/sqlite_tree.h"
#include "src/ledger/subtrees.h"

namespace proofline::ledger::internal {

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
  const std::string& path() const override { return connection_.path(); }

  // For the other parts on this connection (job_leases.cc).
  Connection& connection() { return connection_; }
  /// One append transaction of `entries` (checked as append_batch checks them),
  /// then `also` (when set) in the same transaction, then the signed checkpoint;
  /// all or nothing.
  [[nodiscard]] Status append_batch_then(const std::vector<NewEntry>& entries,
                                         std::vector<std::uint64_t>* seqs,
                                         const std::function<Status()>& also);

 private:
  SqliteLedger(std::string path, const Options& options);

  Status prepare();

  /// Inserts one entry at `seq` inside the caller's transaction, whose leaf hash
  /// `leaf` is (its leaf bytes carry `claims_map` when set: the transaction's last).
  Status insert_entry(std::uint64_t seq, EntryKind kind, const std::string& claim_id,
                      const std::string& time, const std::string& canonical_payload,
                      const Slot& slot, const std::optional<Hash>& claims_map, const Hash& leaf,
                      merkle::Frontier* tree);
  /// An entry ready to insert: its canonical payload and its slot.
  struct Prepared {
    const NewEntry* entry;
    std::string payload;
    std::string payload_sha256;  // hex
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
  // Signed checkpoints (sqlite_checkpoints.cc).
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
  // The claims map (sqlite_claims_map.cc; claims_map.h), for a file of schema 5.
  /// One entry of an append transaction, as the map takes it.
  struct MapInput {
    const std::string* claim_id;
    EntryKind kind;
    std::int64_t version;  // a claim entry's (its slot), else 0
    Hash base_leaf;
  };
  /// Inside an append transaction of the entries `inputs` (after
  /// verify_before_signing checked `tree`, the tree before them): the map root
  /// the last leaf carries now, checked against the tree, then each touched
  /// claim's bucket and path checked against it and updated; the new root, for
  /// the transaction's last leaf, in *root. A claim entry whose version is not
  /// the one after the versions its record counts sets *relabelled to a
  /// Corruption (an entry of the claim was taken out of it), which the caller
  /// returns once the inserts passed the schema's own checks (whose Conflict,
  /// another writer's version, comes first).
  Status advance_claims_map(const merkle::Frontier& tree, const std::vector<MapInput>& inputs,
                            Hash* root, Status* relabelled);
  /// The root the last of the first tree.size() entries carries, its leaf checked
  /// against `tree`; without one (a file migrated, or empty), the map rebuilt
  /// from every entry (each leaf checked, their root `tree`'s) and compared with
  /// the stored tables.
  Status trusted_claims_map_root(const merkle::Frontier& tree, Hash* root);
  /// What a read of one claim checks its entries against (load_claim_map).
  struct ClaimMapCheck {
    bool active = false;  // false: no map root under the anchor; nothing to check
    std::string claim_id;
    std::uint64_t root_seq = 0;                // the entry whose leaf carries the root
    std::optional<claims_map::Record> record;  // none: the map proves the claim absent
    claims_map::Record found;                  // the entries read, folded
  };
  /// Inside a read snapshot: the root the last leaf under `anchor` carries (that
  /// leaf proved included), and `claim_id`'s record or absence proved against it.
  Status load_claim_map(const ReadAnchor& anchor, const std::string& claim_id,
                        ClaimMapCheck* check);
  /// After every entry of the claim was folded into check.found: it is the record.
  Status finish_claim_map(const ClaimMapCheck& check) const;
  /// verify's map check: the root the last entry carries (when an entry carries
  /// one) and the stored tables are those `built` gives (finished).
  Status check_claims_map(const claims_map::Builder& built,
                          const std::optional<std::pair<std::uint64_t, Hash>>& last_root,
                          std::uint64_t size);

  /// The Corruption of a whole read whose leaves do not give the anchor's root,
  /// naming the entries between the older checkpoints that bracket the rewrite.
  Status locate_rewritten(const ReadAnchor& anchor);

  Connection connection_;
  SubtreeStore tree_{&connection_};
  ClaimsMapStore claims_map_{&connection_};
  /// The map root this object last committed, with the tree it ended: trusted by
  /// the next append of this process when the tree is still that one.
  struct CommittedMap {
    std::uint64_t size = 0;
    Hash tree_root{};
    Hash map_root{};
  };
  std::optional<CommittedMap> committed_map_;
  std::optional<CommittedMap> pending_map_;  // this transaction's, until it commits
  Statement insert_entry_;
  Statement next_seq_;
  Statement select_entry_;
  Statement select_all_;
  Statement select_by_claim_;        // every entry of a claim (a scan)
  Statement select_claim_and_jobs_;  // ClaimEntries::kClaimAndJobs (the claim index)
  Statement select_range_;           // entries [?1, ?2), for VerifyBeforeSigning
  Statement insert_head_;
  Statement select_heads_;
  Statement select_leaf_range_;  // for locate_rewritten
  Statement insert_checkpoint_;
  Statement select_checkpoints_;
  Statement select_last_checkpoint_;
  /// The text of a checkpoint note known to verify under options_.signer (this
  /// object signed or checked it): CheckSignedUpTo checks the signature of a stored
  /// note only when its bytes differ from these.
  std::string trusted_note_;
  /// The latest checkpoint note a read checked under log_key() (load_read_anchor).
  std::string read_trusted_note_;
  /// The checkpoint the transaction now ending stored, for RecordSigned.
  std::string stored_note_;
};

}  // namespace proofline::ledger::internal
