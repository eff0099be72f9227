// Signed checkpoints (table checkpoints): signing at the end of an append
// transaction, the refusal to sign over entries nobody signed, and the cheap
// check reports run before they trust the ledger.
#include <random>

#include "src/ledger/checkpoint.h"
#include "src/ledger/merkle.h"
#include "src/ledger/signer_state.h"
#include "src/ledger/sqlite_ledger.h"
#include "src/ledger/utc_time.h"

namespace proofline::ledger::internal {
namespace {

std::string range_text(std::uint64_t first, std::uint64_t end) {
  return std::to_string(first) + ".." + std::to_string(end - 1);
}

}  // namespace

std::optional<note::Verifier> SqliteLedger::log_key() const {
  if (connection_.options().verifier) return *connection_.options().verifier;
  if (connection_.options().signer) return connection_.options().signer->verifier();
  return std::nullopt;
}

Status SqliteLedger::stored_checkpoints(std::vector<StoredCheckpoint>* checkpoints) {
  checkpoints->clear();
  StatementReset reset(&select_checkpoints_);
  int rc;
  while ((rc = select_checkpoints_.step()) == SQLITE_ROW) {
    StoredCheckpoint checkpoint;
    checkpoint.id = select_checkpoints_.column_int64(0);
    checkpoint.size = static_cast<std::uint64_t>(select_checkpoints_.column_int64(1));
    if (!select_checkpoints_.column_hash(2, &checkpoint.root)) {
      return Status::corruption(connection_.path() + ": stored checkpoint " +
                                std::to_string(checkpoint.id) + ": root is not 32 bytes");
    }
    checkpoint.note = std::string(select_checkpoints_.column_text(3));
    checkpoint.time = std::string(select_checkpoints_.column_text(4));
    checkpoints->push_back(std::move(checkpoint));
  }
  if (rc != SQLITE_DONE) return connection_.error("cannot read the stored checkpoints", rc);
  return Status::success();
}

Status SqliteLedger::latest_checkpoint(std::optional<StoredCheckpoint>* latest) {
  latest->reset();
  StatementReset reset(&select_last_checkpoint_);
  const int rc = select_last_checkpoint_.step();
  if (rc == SQLITE_DONE) return Status::success();
  if (rc != SQLITE_ROW) return connection_.error("cannot read the stored checkpoints", rc);
  StoredCheckpoint checkpoint;
  checkpoint.id = select_last_checkpoint_.column_int64(0);
  checkpoint.size = static_cast<std::uint64_t>(select_last_checkpoint_.column_int64(1));
  select_last_checkpoint_.column_hash(2, &checkpoint.root);
  checkpoint.note = std::string(select_last_checkpoint_.column_text(3));
  checkpoint.time = std::string(select_last_checkpoint_.column_text(4));
  *latest = std::move(checkpoint);
  return Status::success();
}

// Checks the latest stored checkpoint's note: it parses, `key` signed it (unless
// its bytes are `trusted_note`, known to verify under it), and its size and root
// columns are the note's.
static Status check_note(const std::string& path, const StoredCheckpoint& stored,
                         const note::Verifier& key, const std::string& trusted_note) {
  const std::string name = path + ": the latest signed checkpoint (size " +
                           std::to_string(stored.size) + ", " + stored.time + ")";
  SignedCheckpoint parsed;
  Status status = parse_signed_checkpoint(stored.note, name, &parsed);
  if (status.ok() && (trusted_note.empty() || stored.note != trusted_note)) {
    status = check_log_signature(parsed, key, name);
  }
  if (!status.ok()) return Status::corruption(status.message());
  if (parsed.body.size != stored.size || parsed.body.root != stored.root) {
    return Status::corruption(name + ": its size or root column differs from the signed note");
  }
  return Status::success();
}

// check_note, then the tree of `size` entries whose root (at the checkpoint's size)
// `root_at` gives.
static Status check_stored(const std::string& path, const StoredCheckpoint& stored,
                           const note::Verifier& key, std::uint64_t size,
                           const std::function<Status(std::uint64_t, Hash*)>& root_at) {
  const std::string name = path + ": the latest signed checkpoint (size " +
                           std::to_string(stored.size) + ", " + stored.time + ")";
  Status status = check_note(path, stored, key, "");
  if (!status.ok()) return status;
  if (stored.size > size) {
    return Status::corruption(name + " covers " + std::to_string(stored.size) +
                                  " entries but the ledger has " + std::to_string(size) +
                                  ": entries were deleted",
                              size);
  }
  if (stored.size < size) {
    return Status::corruption(path + ": entries " + range_text(stored.size, size) +
                                  " are not covered by a signed checkpoint (proofline did not "
                                  "write them)",
                              stored.size);
  }
  Hash root{};
  status = root_at(stored.size, &root);
  if (!status.ok()) return status;
  if (root != stored.root) {
    return Status::corruption(name + ": the stored tree's root at that size is " + to_hex(root) +
                              ", not the signed " + to_hex(stored.root) +
                              ": entries or subtree hashes were rewritten");
  }
  return Status::success();
}

Status SqliteLedger::check_stored_note(const StoredCheckpoint& stored, const note::Verifier& key) {
  // Ed25519 verification is most of an append's CPU time when it is one entry:
  // a note whose bytes this object signed or verified before is not verified again.
  Status status = check_note(connection_.path(), stored, key, trusted_note_);
  if (status.ok()) trusted_note_ = stored.note;
  return status;
}

Status SqliteLedger::rehash_entries(std::uint64_t size, merkle::Frontier* tree) {
  const std::uint64_t begin = tree->size();
  if (begin >= size) return Status::success();
  StatementReset reset(&select_range_);
  select_range_.bind_int64(1, static_cast<std::int64_t>(begin));
  select_range_.bind_int64(2, static_cast<std::int64_t>(size));
  Entry entry;
  int rc;
  while ((rc = select_range_.step()) == SQLITE_ROW) {
    const std::uint64_t expected = tree->size();
    Status status = read_entry_row(select_range_, &entry, /*verify_leaf=*/true);
    if (status.ok() && entry.seq != expected) {
      status = Status::corruption(
          connection_.path() + ": entry " + std::to_string(expected) + " is missing", expected);
    }
    if (!status.ok()) return status;
    tree->add(entry.leaf_hash);
  }
  if (rc != SQLITE_DONE)
    return connection_.error("cannot read entry " + std::to_string(tree->size()), rc);
  if (tree->size() != size) {
    return Status::corruption(
        connection_.path() + ": entry " + std::to_string(tree->size()) + " is missing",
        tree->size());
  }
  return Status::success();
}

Status SqliteLedger::verify_before_signing(const note::Signer& signer,
                                           const merkle::Frontier& now) {
  const std::string refusing = "; refusing to sign, nothing was appended (run proofline verify)";
  const std::uint64_t size = now.size();
  const note::Verifier key = signer.verifier();
  std::optional<StoredCheckpoint> latest;
  Status status = latest_checkpoint(&latest);
  if (status.ok() && latest) status = check_stored_note(*latest, key);
  if (!status.ok()) return Status::corruption(status.message() + refusing, status.bad_seq());
  if (latest && latest->size > size) {
    return Status::corruption(connection_.path() + ": the latest signed checkpoint covers " +
                                  std::to_string(latest->size) + " entries but the ledger has " +
                                  std::to_string(size) + ": entries were deleted" + refusing,
                              size);
  }
  // The signer's own record, unless a restore from a backup is being accepted.
  std::optional<SignedCheckpoint> state;
  if (!connection_.options().signer_state.empty() && !connection_.options().accept_rollback) {
    status = read_signer_state(connection_.options().signer_state, key, &state, trusted_note_);
    if (!status.ok()) return Status::corruption(status.message() + refusing);
  }
  if (state) {
    const std::string disagreement = disagreement_with_state(
        *state, connection_.options().signer_state, size,
        [this](std::uint64_t at, Hash* root) { return tree_.root(at, root); },
        latest ? std::optional<std::uint64_t>(latest->size) : std::nullopt);
    if (!disagreement.empty()) {
      return Status::corruption(
          connection_.path() + ": " + disagreement + refusing + rollback_remedy(),
          std::min(size, state->body.size));
    }
  }
  // The tree the key last vouched for: its own record, else the ledger's latest
  // checkpoint; a ledger it never signed is verified from its first entry.
  std::uint64_t base_size = 0;
  Hash base_root = merkle::root({});
  if (state) {
    base_size = state->body.size;
    base_root = state->body.root;
  } else if (latest) {
    base_size = latest->size;
    base_root = latest->root;
  }
  merkle::Frontier verified;
  status = tree_.load_frontier(base_size, &verified);
  if (status.ok() && verified.root() != base_root) {
    status = Status::corruption(connection_.path() + ": the stored tree's root at size " +
                                std::to_string(base_size) + " is " + to_hex(verified.root()) +
                                ", not the signed " + to_hex(base_root) +
                                ": entries or subtree hashes were rewritten");
  }
  if (status.ok()) status = rehash_entries(size, &verified);
  if (status.ok() && verified.root() != now.root()) {
    status = Status::corruption(connection_.path() + ": the stored subtree hashes of entries " +
                                    range_text(base_size, size) +
                                    " do not match the entries: subtree hashes were rewritten",
                                base_size);
  }
  if (!status.ok()) return Status::corruption(status.message() + refusing, status.bad_seq());
  if (!state && !latest) return Status::success();  // the first checkpoint vouches for them
  if (!latest || latest->size < size) {
    const std::uint64_t first = latest ? latest->size : 0;
    return Status::corruption(connection_.path() + ": entries " + range_text(first, size) +
                                  " are not covered by a signed checkpoint (proofline did not "
                                  "write them, or its checkpoints were deleted)" +
                                  refusing,
                              first);
  }
  if (latest->root != verified.root()) {
    return Status::corruption(connection_.path() + ": the latest signed checkpoint's root " +
                                  to_hex(latest->root) + " is not the root " +
                                  to_hex(verified.root()) + " of the entries" + refusing,
                              base_size);
  }
  return Status::success();
}

Status SqliteLedger::record_signed() {
  if (stored_note_.empty() || connection_.options().signer_state.empty()) return Status::success();
  SignedCheckpoint checkpoint;
  Status status =
      parse_signed_checkpoint(stored_note_, connection_.options().signer_state, &checkpoint);
  stored_note_.clear();
  if (status.ok()) {
    status = record_signer_state(connection_.options().signer_state, checkpoint,
                                 connection_.options().accept_rollback);
  }
  if (!status.ok()) {
    return Status::io_error(status.message() +
                            " (the entries are appended and signed in the ledger; the signer's "
                            "record of them was not updated)");
  }
  return Status::success();
}

Status SqliteLedger::store_checkpoint(const note::Signer& signer, const merkle::Frontier& frontier,
                                      const std::string& time, StoredCheckpoint* stored) {
  StoredCheckpoint checkpoint;
  checkpoint.size = frontier.size();
  checkpoint.root = frontier.root();
  checkpoint.note = ledger::sign_checkpoint(signer, checkpoint.size, checkpoint.root);
  checkpoint.time = time;
  // Signed by this key whether or not the transaction commits.
  trusted_note_ = checkpoint.note;
  stored_note_ = checkpoint.note;
  StatementReset reset(&insert_checkpoint_);
  insert_checkpoint_.bind_int64(1, static_cast<std::int64_t>(checkpoint.size));
  insert_checkpoint_.bind_hash(2, checkpoint.root);
  insert_checkpoint_.bind_text(3, checkpoint.note);
  insert_checkpoint_.bind_text(4, checkpoint.time);
  const int rc = insert_checkpoint_.step();
  if (rc != SQLITE_DONE) return connection_.error("cannot store the signed checkpoint", rc);
  checkpoint.id = sqlite3_last_insert_rowid(connection_.db());
  if (stored != nullptr) *stored = std::move(checkpoint);
  return Status::success();
}

Status SqliteLedger::sign_checkpoint(StoredCheckpoint* checkpoint) {
  if (!connection_.options().signer) {
    return Status::invalid_argument(connection_.path() +
                                    ": cannot sign a checkpoint: no signing key given");
  }
  if (connection_.options().read_only) {
    return Status::invalid_argument(connection_.path() +
                                    ": cannot sign a checkpoint: the ledger was opened read-only");
  }
  Status status = connection_.restore_full_sync();
  if (status.ok()) status = connection_.begin_immediate("cannot sign a checkpoint");
  if (!status.ok()) return status;
  std::uint64_t size = 0;
  merkle::Frontier frontier;
  std::optional<StoredCheckpoint> latest;
  status = next_seq(&size);
  if (status.ok()) status = tree_.load_frontier(size, &frontier);
  if (status.ok()) status = verify_before_signing(*connection_.options().signer, frontier);
  if (status.ok()) status = latest_checkpoint(&latest);
  if (status.ok() && latest && latest->size == size && !connection_.options().accept_rollback) {
    // Already signed (VerifyBeforeSigning verified it under this key).
    connection_.rollback();
    *checkpoint = *latest;
    stored_note_ = latest->note;  // the record may lag a concurrent writer's commit
    return record_signed();
  }
  if (status.ok())
    status =
        store_checkpoint(*connection_.options().signer, frontier, utc_now_iso8601(), checkpoint);
  if (status.ok()) status = connection_.commit("cannot sign a checkpoint");
  if (!status.ok()) {
    connection_.rollback();
    return status;
  }
  return record_signed();
}

Status SqliteLedger::check_latest_checkpoint(StoredCheckpoint* latest_out) {
  const std::optional<note::Verifier> key = log_key();
  if (!key) {
    return Status::invalid_argument(connection_.path() +
                                    ": no log key to check the ledger's signed checkpoint with");
  }
  struct Snapshot {
    sqlite3* db;
    bool began;
    ~Snapshot() {
      if (began) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    }
  } snapshot{connection_.db(),
             sqlite3_get_autocommit(connection_.db()) != 0 &&
                 sqlite3_exec(connection_.db(), "BEGIN", nullptr, nullptr, nullptr) == SQLITE_OK};
  std::optional<StoredCheckpoint> latest;
  std::uint64_t size = 0;
  Status status = latest_checkpoint(&latest);
  if (status.ok()) status = next_seq(&size);
  if (!status.ok()) return status;
  if (!latest && size == 0) {
    if (latest_out != nullptr) *latest_out = StoredCheckpoint{};
    return Status::success();
  }
  if (!latest) {
    return Status::corruption(connection_.path() + ": no signed checkpoint: entries 0.." +
                                  std::to_string(size - 1) +
                                  " are not covered by a signed checkpoint",
                              0);
  }
  status = check_stored(connection_.path(), *latest, *key, size,
                        [this](std::uint64_t at, Hash* root) { return tree_.root(at, root); });
  if (status.ok() && latest_out != nullptr) *latest_out = *latest;
  return status;
}

}  // namespace proofline::ledger::internal

namespace proofline::ledger::internal {

Status SqliteLedger::start_checkpoint_scan(SignedCheckpointScan* scan, VerifyReport* report,
                                           bool in_id_order) {
  const std::optional<note::Verifier> key = log_key();
  report->signatures_checked = key.has_value();
  Statement summary;
  int rc = summary.prepare(connection_.db(),
                           "SELECT count(*), coalesce(max(size), 0), "
                           "(SELECT id FROM checkpoints ORDER BY id DESC LIMIT 1), "
                           "(SELECT size FROM checkpoints ORDER BY id DESC LIMIT 1), "
                           "(SELECT id FROM checkpoints ORDER BY id LIMIT 1) FROM checkpoints");
  if (rc == SQLITE_OK && (rc = summary.step()) == SQLITE_ROW) rc = SQLITE_OK;
  if (rc != SQLITE_OK) return connection_.error("cannot read the stored checkpoints", rc);
  scan->count = static_cast<std::uint64_t>(summary.column_int64(0));
  scan->covered = static_cast<std::uint64_t>(summary.column_int64(1));
  scan->latest_id = summary.column_int64(2);
  scan->latest_size = static_cast<std::uint64_t>(summary.column_int64(3));
  scan->first_id = summary.column_int64(4);
  // The signatures checked: the latest and the first stored checkpoint, and
  // kSampledSignatures others drawn afresh by each verify, unpredictable to whoever
  // wrote the file; every one with Options::verify_all_signatures. Every
  // checkpoint's root is checked against the tree whatever its signature, so an
  // unsampled row with a bad signature asserts only what the tree shows; the
  // latest signature vouches for the whole tree (docs/design.md, "Verify").
  scan->all_signatures = connection_.options().verify_all_signatures;
  if (!scan->all_signatures && scan->count > 0) {
    std::random_device seed;
    std::mt19937_64 draw((static_cast<std::uint64_t>(seed()) << 32) ^ seed());
    std::uniform_int_distribution<std::uint64_t> position(0, scan->count - 1);
    for (int i = 0; i < kSampledSignatures; ++i) scan->sampled.insert(position(draw));
  }
  // In id order SQLite walks the table as stored; in size order it sorts every row
  // (note included) in a temporary b-tree first.
  rc = scan->rows.prepare(
      connection_.db(),
      in_id_order ? "SELECT id, size, root, note, time FROM checkpoints ORDER BY id"
                  : "SELECT id, size, root, note, time FROM checkpoints ORDER BY size, id");
  if (rc != SQLITE_OK) return connection_.error("cannot read the stored checkpoints", rc);
  return next_checkpoint_row(scan);
}

Status SqliteLedger::next_checkpoint_row(SignedCheckpointScan* scan) {
  const int rc = scan->rows.step();
  scan->has_row = rc == SQLITE_ROW;
  if (rc == SQLITE_DONE) return Status::success();
  if (rc != SQLITE_ROW) return connection_.error("cannot read the stored checkpoints", rc);
  StoredCheckpoint& row = scan->row;
  row.id = scan->rows.column_int64(0);
  row.size = static_cast<std::uint64_t>(scan->rows.column_int64(1));
  if (!scan->rows.column_hash(2, &row.root)) {
    return Status::corruption(connection_.path() + ": stored checkpoint " + std::to_string(row.id) +
                              ": root is not 32 bytes");
  }
  const bool check_signature = scan->all_signatures || row.id == scan->latest_id ||
                               row.id == scan->first_id || scan->sampled.count(scan->position) > 0;
  ++scan->position;
  if (!check_signature) return Status::success();
  row.note.assign(scan->rows.column_text(3));
  row.time.assign(scan->rows.column_text(4));
  const std::string name = connection_.path() + ": signed checkpoint " + std::to_string(row.id) +
                           " (size " + std::to_string(row.size) + ", " + row.time + ")";
  SignedCheckpoint parsed;
  Status status = parse_signed_checkpoint(row.note, name, &parsed);
  const std::optional<note::Verifier> key = log_key();
  if (status.ok() && key) status = check_log_signature(parsed, *key, name);
  if (status.ok() && (parsed.body.size != row.size || parsed.body.root != row.root)) {
    status = Status::corruption(name + ": its size or root column differs from the signed note");
  }
  if (!status.ok()) {
    return Status::corruption(status.message() + " (a checkpoint not signed by the log key)");
  }
  ++scan->signatures;
  return Status::success();
}

Status SqliteLedger::check_checkpoints_at(const merkle::Frontier& tree,
                                          SignedCheckpointScan* scan) {
  bool have_root = false;
  Hash root{};
  while (scan->has_row && scan->row.size <= tree.size()) {
    if (scan->row.size < tree.size()) {
      // Sizes are visited in order, so this one was passed over: impossible for a
      // well-formed size, but a negative one (written by hand) lands here.
      return Status::corruption(connection_.path() + ": signed checkpoint " +
                                std::to_string(scan->row.id) +
                                " has a size no tree has: checkpoints were written by hand");
    }
    if (!have_root) {
      root = tree.root();
      have_root = true;
    }
    if (root != scan->row.root) {
      return Status::corruption(
          connection_.path() + ": signed checkpoint " + std::to_string(scan->row.id) + " (" +
              std::to_string(scan->row.size) + ":" + to_hex(scan->row.root) +
              ") does not match entries 0.." + std::to_string(tree.size()) + " (their root is " +
              to_hex(root) + "): the checkpoint or earlier entries were rewritten",
          tree.size() == 0 ? 0 : tree.size() - 1);
    }
    Status status = next_checkpoint_row(scan);
    if (!status.ok()) return status;
  }
  return Status::success();
}

Status SqliteLedger::check_coverage(std::uint64_t size,
                                    const std::vector<std::vector<Hash>>& by_height,
                                    const SignedCheckpointScan& scan, VerifyReport* report) {
  for (std::size_t height = 0; height < by_height.size(); ++height) {
    const std::uint64_t complete = height >= 64 ? 0 : size >> height;
    if (by_height[height].size() > complete) {
      return Status::corruption(connection_.path() + ": a stored subtree hash of height " +
                                std::to_string(height) + " covers entries beyond the last one (" +
                                std::to_string(size) + "): entries were deleted");
    }
  }
  report->checkpoints_checked = scan.count;
  report->signatures_verified = scan.signatures;
  report->covered = scan.covered;
  if (scan.covered < size && (scan.count > 0 || log_key())) {
    return Status::corruption(connection_.path() + ": entries " + range_text(scan.covered, size) +
                                  " are not covered by a signed checkpoint (proofline did not "
                                  "write them, or wrote them without the log key)",
                              scan.covered);
  }
  return Status::success();
}

}  // namespace proofline::ledger::internal
