#pragma once
// A Ledger is an append-only, tamper-evident log of claims and verdicts stored in
// one SQLite file. Every entry is a leaf of an RFC 6962 Merkle tree:
//   leaf hash = SHA-256(0x00 ‖ entry bytes), node hash = SHA-256(0x01 ‖ left ‖ right),
// where the entry bytes are the canonical JSON of {seq, kind, claim_id, time, payload}
// (entry_bytes below).
//
// A Ledger is safe for use by several processes at once: every append runs in its
// own BEGIN IMMEDIATE transaction (WAL journal, synchronous=FULL, a busy timeout),
// so an entry is either whole or absent after a crash. A Ledger object itself is
// not thread-safe; give each thread its own.
//
// Errors are values (Status); a ledger that finds a bad entry says which one.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/common/sha256.h"

namespace proofline::ledger {

using Hash = Sha256Digest;

namespace note {
struct Signer;
struct Verifier;
}  // namespace note

/// What a failed call says, and whose the failure is (the CLI turns each code into
/// one exit status, README "Exit status"):
///   kNotFound, kInvalidArgument, kNotSupported  the caller's input: no ledger at the
///       path (ENOENT, no directory), a directory or a file that is not a ledger
///       (SQLITE_NOTADB, no proofline application id), a schema this build does not
///       read, an argument out of range;
///   kCorruption  the file is damaged or was tampered with (SQLITE_CORRUPT, a bad hash
///       or signature): a negative result, not an error of the caller;
///   kIoError  the system failed on a good input: SQLITE_FULL, SQLITE_IOERR_*,
///       SQLITE_READONLY, SQLITE_PERM, SQLITE_CANTOPEN on an existing file, a busy
///       timeout, a read-only file or directory, an OS call's errno;
///   kConflict  another writer got there first (SQLITE_CONSTRAINT): re-read, decide again.
class [[nodiscard]] Status {
 public:
  enum class Code {
    kOk,
    kNotFound,
    kCorruption,
    kIoError,
    kInvalidArgument,
    kNotSupported,
    kConflict
  };

  Status() = default;
  static Status success() { return Status(); }
  static Status not_found(std::string message) {
    return Status(Code::kNotFound, std::move(message));
  }
  static Status corruption(std::string message, std::optional<std::uint64_t> seq = std::nullopt) {
    Status s(Code::kCorruption, std::move(message));
    s.bad_seq_ = seq;
    return s;
  }
  static Status io_error(std::string message) { return Status(Code::kIoError, std::move(message)); }
  static Status invalid_argument(std::string message) {
    return Status(Code::kInvalidArgument, std::move(message));
  }
  static Status not_supported(std::string message) {
    return Status(Code::kNotSupported, std::move(message));
  }

  /// An append the schema's integrity constraints refused (a second version 1 of a
  /// claim, a version out of order, a unique key its claim already holds, such as a
  /// second decisive verdict of one job): another writer got there first; re-read
  /// and decide again.
  static Status conflict(std::string message) {
    return Status(Code::kConflict, std::move(message));
  }

  bool ok() const { return code_ == Code::kOk; }
  bool is_conflict() const { return code_ == Code::kConflict; }
  bool is_not_found() const { return code_ == Code::kNotFound; }
  bool is_corruption() const { return code_ == Code::kCorruption; }
  bool is_io_error() const { return code_ == Code::kIoError; }
  bool is_invalid_argument() const { return code_ == Code::kInvalidArgument; }
  bool is_not_supported() const { return code_ == Code::kNotSupported; }
  Code code() const { return code_; }
  /// One line naming the file, the entry and what is wrong.
  const std::string& message() const { return message_; }
  /// For a corruption: the sequence number of the first bad entry, when one is to blame.
  std::optional<std::uint64_t> bad_seq() const { return bad_seq_; }
  std::string to_string() const;

 private:
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}
  Code code_ = Code::kOk;
  std::string message_;
  std::optional<std::uint64_t> bad_seq_;
};

enum class EntryKind { kClaimRegistered, kClaimAmended, kVerdict, kTreeHead };

/// "claim_registered", "claim_amended", "verdict", "tree_head".
const char* to_string(EntryKind kind);
std::optional<EntryKind> parse_entry_kind(const std::string& text);

/// What an entry is unique under within its claim (schema.sql, column slot): an
/// append is refused (Conflict) when the entry's claim already holds an entry
/// under the same key. The writer decides it and passes it with the entry (for a
/// verdict: claims::verdict_unique_key, src/claims/verdict_key.h); the ledger
/// stores and compares it and never derives it from the payload.
///
/// The key is not part of the leaf bytes (entry_bytes), so no leaf hash or signed
/// checkpoint covers it: a writer with a modified binary, or a hand-edited file,
/// can store any key. It is sound because the payload is covered and the key is a
/// function of the payload: every reader that relies on a verdict's key (status,
/// show, report, run) recomputes it from the payload and refuses an entry whose
/// stored key differs, as a Corruption naming it (claims::check_verdict_key).
struct UniqueKey {
  std::string text;  // compared as bytes; at most kMaxBytes
  static constexpr std::size_t kMaxBytes = 4096;
  bool operator==(const UniqueKey& other) const { return text == other.text; }
  bool operator!=(const UniqueKey& other) const { return text != other.text; }
};

/// What a caller appends. The ledger assigns seq and time.
struct NewEntry {
  EntryKind kind = EntryKind::kVerdict;
  std::string claim_id;    // empty for entries that belong to no claim (tree heads)
  nlohmann::json payload;  // stored in canonical form; must be finite JSON
  /// None: unique under nothing. Claim entries take none (InvalidArgument): the
  /// ledger holds them unique under their payload's version itself (schema.sql).
  std::optional<UniqueKey> unique_key = std::nullopt;
};

/// An entry as stored. Sequence numbers start at 0 and have no gaps; seq is also
/// the leaf index in the Merkle tree.
struct Entry {
  std::uint64_t seq = 0;
  EntryKind kind = EntryKind::kVerdict;
  std::string claim_id;
  std::string time;     // UTC, ISO 8601 with microseconds, e.g. 2026-12-13T11:21:28.123456Z
  std::string payload;  // canonical JSON text
  Hash leaf_hash{};
  /// The writer's key as stored (NewEntry::unique_key); not covered by leaf_hash.
  /// A file of schema 2 read as it is gives the key its migration would store.
  std::optional<UniqueKey> unique_key = std::nullopt;
  /// The claims map root (claims_map.h) its leaf carries: set on the last entry of
  /// every append transaction of schema 5, covered by leaf_hash.
  std::optional<Hash> claims_map = std::nullopt;

  nlohmann::json payload_json() const { return nlohmann::json::parse(payload); }
};

/// The bytes that are hashed into an entry's leaf (schema 2): canonical_json of the
/// object {claim_id, kind, payload_sha256, seq, time}, where payload_sha256 is the
/// lower-case hex SHA-256 of `canonical_payload` exactly as stored. The leaf thus
/// stays small (a tile entry is at most 65 535 bytes, c2sp.org/tlog-tiles) however
/// large the payload (agent results reach 16 MiB); the payload is exported beside
/// it and checked against its hash. Any other spelling of the same payload gives
/// another hash, which is how verify notices a re-spelled payload.
/// Schema 5: the last entry of every append transaction has a sixth field,
/// claims_map (the lower-case hex root of the claims map after the transaction,
/// claims_map.h), between claim_id and kind in the sorted order; `claims_map`
/// null leaves it out, as every other entry's leaf does.
/// Throws std::invalid_argument if `claim_id` or `time` is not valid UTF-8.
std::string entry_bytes(std::uint64_t seq, EntryKind kind, const std::string& claim_id,
                        const std::string& time, const std::string& canonical_payload,
                        const Hash* claims_map = nullptr);
/// entry_bytes of a payload whose hex SHA-256 is `payload_sha256`.
std::string entry_bytes_of_digest(std::uint64_t seq, EntryKind kind, const std::string& claim_id,
                                  const std::string& time, const std::string& payload_sha256,
                                  const Hash* claims_map = nullptr);
/// entry_bytes of a stored entry, with the claims_map field it carries.
std::string entry_bytes(const Entry& entry);

/// Throws std::invalid_argument, as entry_bytes would, unless `text` (a claim id)
/// is valid UTF-8.
void check_leaf_text(const std::string& text);

struct TreeHead {
  std::uint64_t size = 0;
  Hash root{};       // SHA-256 of the empty string for size 0 (RFC 6962 §2.1)
  std::string time;  // UTC, when the head was computed or stored
};

struct Options {
  bool create_if_missing = true;
  /// How long an append waits for other writers before giving up, in milliseconds.
  int busy_timeout_ms = 60000;
  /// Opens the file for reading only (verify, head, log); a ledger in a read-only
  /// directory is still readable.
  bool read_only = false;
  /// Caps the file at this many database pages (0: no cap). Appends beyond it fail
  /// as on a full disk; used for quotas and to test that nothing is half-written.
  std::int64_t max_page_count = 0;
  /// When set, every append transaction ends by signing a C2SP checkpoint of the
  /// new tree with this key (stored in the checkpoints table). It signs only over
  /// entries it has verified: before the first insert it checks every entry since
  /// the last checkpoint it trusts (its own record, `signer_state`, else the
  /// latest stored checkpoint; for a ledger it never signed, every entry) against
  /// its payload, rebuilds the tree from that checkpoint through them, and refuses
  /// (Corruption naming the first entry it cannot verify, nothing appended) unless
  /// the latest stored checkpoint verifies under the key and covers every entry.
  std::shared_ptr<const note::Signer> signer;
  /// The signer's own record of the last checkpoint it signed (signer_state.h;
  /// the CLI uses KEY.state). When set, an append refuses a ledger that lost
  /// entries, checkpoints or its history against the record, and each signed
  /// append updates it after the commit.
  std::string signer_state;
  /// Trust the ledger's own latest checkpoint instead of `signer_state`, and
  /// replace the record with the next checkpoint signed: a restore from a backup
  /// made on purpose (the caller says first what is given up).
  bool accept_rollback = false;
  /// Checks each entry get() and for_each() return against its stored leaf hash
  /// (the payload and fields hash to it) and that leaf hash against the latest
  /// signed checkpoint, so that an entry rewritten together with its leaf hash
  /// (and any stored subtree or head) is refused: a whole read recomputes the root
  /// of the leaves it read once (O(n)); a read of one claim or one entry checks an
  /// RFC 9162 inclusion proof per entry (O(log n) each). The checkpoint's
  /// signature is checked under the log key when one is known. An entry no
  /// checkpoint covers is refused when the ledger has a checkpoint or `verifier`
  /// is set. Each failure is a Corruption naming the entry. Off only for a reader
  /// told to read anyway.
  bool check_leaves = true;
  /// verify() checks the signature of every stored checkpoint, not only the
  /// latest's, the first's and a fresh random sample's (every root is checked
  /// either way): for an auditor, at about 50 µs a checkpoint.
  bool verify_all_signatures = false;
  /// The log's verifier key, for Verify and check_latest_checkpoint (default: the
  /// signer's). Without either, stored checkpoints' signatures are not checked.
  std::shared_ptr<const note::Verifier> verifier;
};

/// A signed checkpoint as stored in the ledger (its own table, not an entry).
struct StoredCheckpoint {
  std::int64_t id = 0;
  std::uint64_t size = 0;
  Hash root{};
  std::string note;  // the C2SP signed note text
  std::string time;
};

/// What verify found. On failure `status` names the first bad entry or head.
struct VerifyReport {
  Status status;
  std::uint64_t entries_checked = 0;
  std::uint64_t heads_checked = 0;
  TreeHead head;                          // recomputed head of the whole ledger (when intact)
  std::uint64_t checkpoints_checked = 0;  // stored signed checkpoints matched
  bool signatures_checked = false;        // whether a log key checked their signatures
  std::uint64_t signatures_verified = 0;  // how many notes were parsed and checked
  std::uint64_t covered = 0;              // entries [0, covered) lie under a signed checkpoint
};

/// Which entries of a claim ForEach visits.
enum class ClaimEntries {
  /// Every entry of the claim, found by reading the whole log.
  kAll,
  /// Its entries, found through the claim index in time proportional to their
  /// number. A file of schema 2 or 3 read as it is leaves out a verdict without
  /// an inputs_key (it belongs to no job; no `proofline run` writes one): its
  /// claim index does not hold it.
  kClaimAndJobs,
};

class Ledger {
 public:
  /// Schema version this build writes; a file with a newer one is refused.
  static constexpr int kSchemaVersion = 5;
  /// The oldest schema version this build reads: a file of version 2, 3 or 4 is
  /// read as it is when opened read-only, and migrated in place to version 5 (one
  /// transaction, leaf bytes unchanged, the claims map built; migration.h) when
  /// opened for writing.
  static constexpr int kOldestReadableSchemaVersion = 2;

  /// Opens (and creates, unless options say otherwise) the ledger at `path`.
  /// A file that is not a ledger, or of a newer schema, is refused with a message.
  static Status open(const std::string& path, const Options& options,
                     std::unique_ptr<Ledger>* ledger);

  virtual ~Ledger() = default;

  /// Appends one entry in its own transaction; stores its seq in *seq.
  virtual Status append(const NewEntry& entry, std::uint64_t* seq) = 0;
  /// Appends all entries in one transaction: all are stored or none.
  virtual Status append_batch(const std::vector<NewEntry>& entries,
                              std::vector<std::uint64_t>* seqs) = 0;

  virtual Status get(std::uint64_t seq, Entry* entry) = 0;
  /// Calls `visit` for each entry in seq order (optionally only those of one
  /// claim, as `which` says); stops early when it returns false. A whole read's
  /// root is checked against the signed checkpoint after the last visit
  /// (Options::check_leaves): what was visited counts only when it returns OK.
  /// A read of one claim (schema 5, check_leaves, a signed checkpoint whose last
  /// leaf carries a claims map root) also proves that it saw all of the claim's
  /// entries: they must fold to the claim's record in the signed claims map
  /// (claims_map.h), or the map must prove the claim absent; it reads them all,
  /// visited or not, and a difference is a Corruption naming the claim (an entry
  /// of it was removed or relabelled, or the map tables were edited).
  virtual Status for_each(const std::function<bool(const Entry&)>& visit,
                          const std::optional<std::string>& claim_id = std::nullopt,
                          ClaimEntries which = ClaimEntries::kAll) = 0;
  virtual Status size(std::uint64_t* size) = 0;

  /// The Merkle tree head over every entry now in the ledger.
  virtual Status current_head(TreeHead* head) = 0;
  /// Computes the current head, stores it in the heads table and appends a
  /// tree_head entry recording it. Returns the stored head.
  virtual Status publish_head(TreeHead* head) = 0;
  /// Stored heads, oldest first.
  virtual Status stored_heads(std::vector<TreeHead>* heads) = 0;

  /// The tree head of the first `size` entries, from the stored subtree hashes (O(log n)).
  virtual Status head_at(std::uint64_t size, TreeHead* head) = 0;
  /// MTH of perfect subtree (height, index): leaves [index·2^height, (index+1)·2^height).
  virtual Status subtree_hash(int height, std::uint64_t index, Hash* hash) = 0;

  /// Signs the current tree head with the Options signer (same checks as an
  /// append), stores the checkpoint unless the latest one already says the same,
  /// and returns it.
  virtual Status sign_checkpoint(StoredCheckpoint* checkpoint) = 0;
  /// Stored signed checkpoints, oldest first.
  virtual Status stored_checkpoints(std::vector<StoredCheckpoint>* checkpoints) = 0;
  /// The cheap check reports run first: the latest stored checkpoint verifies under
  /// the log key, covers every entry, and its root is the root recomputed from the
  /// stored subtree hashes. O(log n); does not rehash the entries (Verify does).
  virtual Status check_latest_checkpoint(StoredCheckpoint* latest) = 0;

  /// RFC 6962 §2.1.1 audit path of leaf `index` in the tree of the first `tree_size` leaves.
  virtual Status inclusion_proof(std::uint64_t index, std::uint64_t tree_size,
                                 std::vector<Hash>* proof) = 0;
  /// RFC 6962 §2.1.2 consistency proof between the trees of sizes `old_size` <= `new_size`.
  virtual Status consistency_proof(std::uint64_t old_size, std::uint64_t new_size,
                                   std::vector<Hash>* proof) = 0;

  /// Recomputes every leaf hash from the stored fields, checks sequence numbers,
  /// every stored head and tree_head entry against the recomputed tree, and (when
  /// given) that `expected` is consistent with the current tree.
  virtual VerifyReport verify(const std::optional<TreeHead>& expected = std::nullopt) = 0;

  /// The file this ledger lives in.
  virtual const std::string& path() const = 0;
};

}  // namespace proofline::ledger
