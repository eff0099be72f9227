#include "src/ledger/sqlite_ledger.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <random>
#include <stdexcept>
#include <thread>

#include "src/common/canonical_json.h"
#include "src/ledger/merkle.h"
#include "src/ledger/migration.h"
#include "src/ledger/utc_time.h"

namespace proofline::ledger {
namespace internal {
namespace {

// The entry columns every read selects, the slot and the claims map root last
// (read_entry_row). A version-2 file has no slot column: its reads compute the
// slot its migration would store (migration.h); no file before 5 has claims_map.
std::string entry_columns(int schema_version) {
  return std::string("seq, kind, claim_id, time, payload, leaf_hash, ") +
         (schema_version == 2 ? std::string(kSchema3KeySql) + " AS slot" : "slot") +
         (schema_version >= 5 ? ", claims_map" : ", NULL AS claims_map");
}

// Binds `slot` to parameter `index` of `statement`.
void bind_slot(Statement* statement, int index, const Slot& slot) {
  switch (slot.type) {
    case Slot::Type::kNull:
      statement->bind_null(index);
      return;
    case Slot::Type::kVersion:
      statement->bind_int64(index, slot.version);
      return;
    case Slot::Type::kKey:
      statement->bind_text(index, slot.key);
      return;
  }
}

}  // namespace

SqliteLedger::SqliteLedger(std::string path, const Options& options)
    : connection_(std::move(path), options) {}

Status SqliteLedger::open(const std::string& path, const Options& options,
                          std::unique_ptr<Ledger>* ledger) {
  std::unique_ptr<SqliteLedger> opened(new SqliteLedger(path, options));
  Status status = opened->connection_.open();
  if (status.ok() && !options.read_only && opened->connection_.schema_version() < kSchemaVersion) {
    status = migrate(&opened->connection_);
  }
  if (status.ok()) status = opened->prepare();
  if (!status.ok()) return status;
  *ledger = std::move(opened);
  return Status::success();
}

Status SqliteLedger::prepare() {
  const std::string columns = entry_columns(connection_.schema_version());
  // A file of schema 2 or 3 is only ever read (a writer migrated it at open). Its
  // claim index holds the entries of a claim but verdicts without an inputs_key
  // (schema 2: entries_by_claim holds every entry, and the query leaves those out).
  std::string claim_and_jobs = "claim_id = ?1";
  if (connection_.schema_version() == 2) {
    claim_and_jobs +=
        " AND (kind <> 'verdict' OR json_extract(payload, '$.inputs_key') IS NOT NULL)";
  } else if (connection_.schema_version() == 3) {
    claim_and_jobs += " AND slot IS NOT NULL";
  }
  struct {
    Statement* statement;
    std::string sql;
  } const statements[] = {
      {&insert_entry_, connection_.schema_version() < kSchemaVersion
                           ? ""
                           : "INSERT INTO entries (seq, kind, claim_id, time, payload, leaf_hash, "
                             "slot, claims_map) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)"},
      {&next_seq_, "SELECT COALESCE(MAX(seq) + 1, 0) FROM entries"},
      {&select_entry_, "SELECT " + columns + " FROM entries WHERE seq = ?1"},
      {&select_all_, "SELECT " + columns + " FROM entries ORDER BY seq"},
      {&select_by_claim_, "SELECT " + columns + " FROM entries WHERE claim_id = ?1 ORDER BY seq"},
      {&select_claim_and_jobs_,
       "SELECT " + columns + " FROM entries WHERE " + claim_and_jobs + " ORDER BY seq"},
      {&select_range_,
       "SELECT " + columns + " FROM entries WHERE seq >= ?1 AND seq < ?2 ORDER BY seq"},
      {&insert_head_, "INSERT INTO tree_heads (size, root, time) VALUES (?1, ?2, ?3)"},
      {&select_heads_, "SELECT size, root, time FROM tree_heads ORDER BY size"},
  };
  for (const auto& [statement, sql] : statements) {
    if (sql.empty()) continue;
    const int rc = statement->prepare(connection_.db(), sql);
    if (rc != SQLITE_OK) {
      return Status::corruption(connection_.path() +
                                ": damaged ledger schema: " + sqlite3_errmsg(connection_.db()));
    }
  }
  Status status = tree_.prepare();
  if (status.ok() && connection_.schema_version() >= 5) status = claims_map_.prepare();
  if (!status.ok()) return status;
  // Signed checkpoints (sqlite_checkpoints.cc), and the leaves a rewritten read is
  // located by (sqlite_read_checks.cc).
  const struct {
    Statement* statement;
    const char* sql;
  } more[] = {
      {&insert_checkpoint_,
       "INSERT INTO checkpoints (size, root, note, time) VALUES (?1, ?2, ?3, ?4)"},
      {&select_checkpoints_, "SELECT id, size, root, note, time FROM checkpoints ORDER BY id"},
      {&select_last_checkpoint_,
       "SELECT id, size, root, note, time FROM checkpoints ORDER BY id DESC LIMIT 1"},
      {&select_leaf_range_,
       "SELECT seq, leaf_hash FROM entries WHERE seq >= ?1 AND seq < ?2 ORDER BY seq"},
  };
  for (const auto& [statement, sql] : more) {
    if (statement->prepare(connection_.db(), sql) != SQLITE_OK) {
      return Status::corruption(connection_.path() +
                                ": damaged ledger schema: " + sqlite3_errmsg(connection_.db()));
    }
  }
  return Status::success();
}

Status SqliteLedger::next_seq(std::uint64_t* seq) {
  StatementReset reset(&next_seq_);
  const int rc = next_seq_.step();
  if (rc != SQLITE_ROW) return connection_.error("cannot read the last entry", rc);
  *seq = static_cast<std::uint64_t>(next_seq_.column_int64(0));
  return Status::success();
}

Status SqliteLedger::insert_entry(std::uint64_t seq, EntryKind kind, const std::string& claim_id,
                                  const std::string& time, const std::string& canonical_payload,
                                  const Slot& slot, const std::optional<Hash>& claims_map,
                                  const Hash& leaf, merkle::Frontier* tree) {
  StatementReset reset(&insert_entry_);
  insert_entry_.bind_int64(1, static_cast<std::int64_t>(seq));
  insert_entry_.bind_text(2, to_string(kind));
  insert_entry_.bind_text(3, claim_id);
  insert_entry_.bind_text(4, time);
  insert_entry_.bind_text(5, canonical_payload);
  insert_entry_.bind_hash(6, leaf);
  bind_slot(&insert_entry_, 7, slot);
  if (claims_map) {
    insert_entry_.bind_hash(8, *claims_map);
  } else {
    insert_entry_.bind_null(8);
  }
  const int rc = insert_entry_.step();
  if (rc != SQLITE_DONE) return connection_.error("cannot append entry " + std::to_string(seq), rc);
  return tree_.add_leaf(tree, leaf);
}

Status SqliteLedger::append_canonical(const std::vector<Prepared>& entries,
                                      std::vector<std::uint64_t>* seqs,
                                      const std::function<Status()>& also) {
  if (connection_.options().read_only) {
    return Status::invalid_argument(connection_.path() +
                                    ": cannot append: the ledger was opened read-only");
  }
  Status status = connection_.restore_full_sync();
  if (!status.ok()) return status;
  status = connection_.begin_immediate("cannot append");
  if (!status.ok()) return status;
  std::uint64_t next = 0;
  status = next_seq(&next);
  merkle::Frontier tree;
  if (status.ok()) status = tree_.load_frontier(next, &tree);
  if (status.ok() && connection_.options().signer)
    status = verify_before_signing(*connection_.options().signer, tree);
  std::vector<std::uint64_t> assigned;
  assigned.reserve(entries.size());
  // One transaction is one instant: every entry of a batch gets the same time.
  const std::string time = utc_now_iso8601();
  // The claims map after these entries, for the last one's leaf.
  std::optional<Hash> map_root;
  std::vector<MapInput> inputs;
  Status relabelled;
  if (status.ok()) {
    inputs.reserve(entries.size());
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Prepared& entry = entries[i];
      const Hash base = merkle::leaf_hash(entry_bytes_of_digest(
          next + i, entry.entry->kind, entry.entry->claim_id, time, entry.payload_sha256));
      inputs.push_back({&entry.entry->claim_id, entry.entry->kind,
                        entry.slot.type == Slot::Type::kVersion ? entry.slot.version : 0, base});
    }
    map_root.emplace();
    status = advance_claims_map(tree, inputs, &*map_root, &relabelled);
  }
  for (std::size_t i = 0; status.ok() && i < entries.size(); ++i) {
    const Prepared& entry = entries[i];
    const bool last = i + 1 == entries.size();
    // Every leaf but the last is its base leaf; the last carries the map root.
    const Hash leaf = last ? merkle::leaf_hash(entry_bytes_of_digest(
                                 next, entry.entry->kind, entry.entry->claim_id, time,
                                 entry.payload_sha256, &*map_root))
                           : inputs[i].base_leaf;
    status = insert_entry(next, entry.entry->kind, entry.entry->claim_id, time, entry.payload,
                          entry.slot, last ? map_root : std::nullopt, leaf, &tree);
    assigned.push_back(next++);
  }
  if (status.ok()) status = relabelled;
  if (status.ok() && also) status = also();
  if (status.ok() && connection_.options().signer)
    status = store_checkpoint(*connection_.options().signer, tree, time, nullptr);
  if (status.ok()) pending_map_ = CommittedMap{tree.size(), tree.root(), *map_root};
  if (status.ok()) status = connection_.commit("cannot append");
  if (!status.ok()) {
    connection_.rollback();
    return status;
  }
  committed_map_ = pending_map_;
  status = record_signed();
  if (!status.ok()) return status;
  if (seqs != nullptr) *seqs = std::move(assigned);
  return Status::success();
}

Status SqliteLedger::append(const NewEntry& entry, std::uint64_t* seq) {
  std::vector<std::uint64_t> seqs;
  Status status = append_batch({entry}, &seqs);
  if (status.ok() && seq != nullptr) *seq = seqs.front();
  return status;
}

Status SqliteLedger::canonicalize_batch(const std::vector<NewEntry>& entries,
                                        std::vector<Prepared>* prepared) const {
  prepared->reserve(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const NewEntry& entry = entries[i];
    const auto where = [&] {
      return connection_.path() + ": cannot append entry " + std::to_string(i) + " of the batch";
    };
    if (entry.kind == EntryKind::kTreeHead) {
      return Status::invalid_argument(where() + ": tree_head entries are written by PublishHead");
    }
    // A tile entry is at most 65 535 bytes (c2sp.org/tlog-tiles); the leaf holds
    // the claim id and fixed-size fields, so the claim id bounds it.
    if (entry.claim_id.size() > 64000) {
      return Status::invalid_argument(where() + ": claim id longer than 64 000 bytes");
    }
    if (entry.unique_key &&
        (entry.kind == EntryKind::kClaimRegistered || entry.kind == EntryKind::kClaimAmended)) {
      return Status::invalid_argument(where() +
                                      ": a claim entry takes no unique key (it is unique "
                                      "under its version)");
    }
    if (entry.unique_key && entry.unique_key->text.size() > UniqueKey::kMaxBytes) {
      return Status::invalid_argument(where() + ": unique key longer than " +
                                      std::to_string(UniqueKey::kMaxBytes) + " bytes");
    }
    try {
      check_leaf_text(entry.claim_id);
      std::string payload = canonical_json(entry.payload);
      std::string digest = sha256_hex(payload);
      prepared->push_back({&entry, std::move(payload), std::move(digest), slot_of(entry)});
    } catch (const std::invalid_argument& error) {
      return Status::invalid_argument(where() + ": " + error.what());
    }
  }
  return Status::success();
}

Status SqliteLedger::append_batch(const std::vector<NewEntry>& entries,
                                  std::vector<std::uint64_t>* seqs) {
  return append_batch_then(entries, seqs, nullptr);
}

Status SqliteLedger::append_batch_then(const std::vector<NewEntry>& entries,
                                       std::vector<std::uint64_t>* seqs,
                                       const std::function<Status()>& also) {
  std::vector<Prepared> prepared;
  // Bad input is refused before the transaction starts, so nothing is half-written.
  Status status = canonicalize_batch(entries, &prepared);
  if (!status.ok()) return status;
  if (entries.empty()) {
    if (seqs != nullptr) seqs->clear();
    return Status::success();
  }
  return append_canonical(prepared, seqs, also);
}

Status SqliteLedger::check_leaf(const Entry& entry) const {
  const std::string where = connection_.path() + ": entry " + std::to_string(entry.seq);
  Hash recomputed{};
  try {
    recomputed = merkle::leaf_hash(entry_bytes(entry));
  } catch (const std::invalid_argument&) {
    return Status::corruption(where + ": fields are not valid UTF-8 (edited)", entry.seq);
  }
  if (recomputed != entry.leaf_hash) {
    return Status::corruption(
        where + ": leaf hash does not match its contents (payload or fields edited)", entry.seq);
  }
  return Status::success();
}

Status SqliteLedger::read_entry_row(const Statement& row, Entry* entry, bool verify_leaf) const {
  entry->seq = static_cast<std::uint64_t>(row.column_int64(0));
  const std::string_view kind = row.column_text(1);
  const std::optional<EntryKind> parsed = parse_entry_kind(std::string(kind));
  if (!parsed) {
    return Status::corruption(connection_.path() + ": entry " + std::to_string(entry->seq) +
                                  ": unknown kind '" + std::string(kind) + "'",
                              entry->seq);
  }
  entry->kind = *parsed;
  // assign() reuses the strings' capacity when one Entry visits many rows.
  entry->claim_id.assign(row.column_text(2));
  entry->time.assign(row.column_text(3));
  entry->payload.assign(row.column_text(4));
  if (!row.column_hash(5, &entry->leaf_hash)) {
    return Status::corruption(connection_.path() + ": entry " + std::to_string(entry->seq) +
                                  ": stored leaf hash is not 32 bytes",
                              entry->seq);
  }
  // Only a text slot is a writer's key: an integer is a claim entry's version (or,
  // in a file of schema 3, -1 - seq).
  if (row.column_type(6) == SQLITE_TEXT) {
    if (!entry->unique_key) entry->unique_key.emplace();
    entry->unique_key->text.assign(row.column_text(6));
  } else {
    entry->unique_key.reset();
  }
  if (row.column_type(7) == SQLITE_NULL) {
    entry->claims_map.reset();
  } else if (Hash root{}; row.column_hash(7, &root)) {
    entry->claims_map = root;
  } else {
    return Status::corruption(connection_.path() + ": entry " + std::to_string(entry->seq) +
                                  ": stored claims map root is not 32 bytes",
                              entry->seq);
  }
  return verify_leaf ? check_leaf(*entry) : Status::success();
}

Status SqliteLedger::get(std::uint64_t seq, Entry* entry) {
  ReadSnapshot snapshot(connection_.db());
  ReadAnchor anchor;
  Status status = load_read_anchor(&anchor);
  if (!status.ok()) return status;
  StatementReset reset(&select_entry_);
  select_entry_.bind_int64(1, static_cast<std::int64_t>(seq));
  const int rc = select_entry_.step();
  if (rc == SQLITE_DONE) {
    return Status::not_found(connection_.path() + ": no entry " + std::to_string(seq));
  }
  if (rc != SQLITE_ROW) return connection_.error("cannot read entry " + std::to_string(seq), rc);
  status = read_entry_row(select_entry_, entry, connection_.options().check_leaves);
  return status.ok() ? check_included(*entry, anchor) : status;
}

Status SqliteLedger::for_each(const std::function<bool(const Entry&)>& visit,
                              const std::optional<std::string>& claim_id, ClaimEntries which) {
  // The anchor and the entries are one snapshot, whoever appends meanwhile.
  ReadSnapshot snapshot(connection_.db());
  ReadAnchor anchor;
  Status status = load_read_anchor(&anchor);
  if (!status.ok()) return status;
  Statement& query = !claim_id                              ? select_all_
                     : which == ClaimEntries::kClaimAndJobs ? select_claim_and_jobs_
                                                            : select_by_claim_;
  // A read of one claim proves with the signed claims map that it sees all of
  // the claim's entries (sqlite_claims_map.cc); it reads them all, visited or not.
  // An entry's own failure is reported before the map's, which it may cause.
  ClaimMapCheck map_check;
  const Status map_status = claim_id ? load_claim_map(anchor, *claim_id, &map_check) : Status();
  StatementReset reset(&query);
  if (claim_id) query.bind_text(1, *claim_id);
  // A whole read hashes its leaves into one tree, checked against the anchor once
  // at the end; a claim's entries are each proved included as they are read.
  const bool whole = !claim_id && anchor.checked;
  merkle::Frontier tree;
  Entry entry;
  bool to_the_end = true;
  int rc;
  while ((rc = query.step()) == SQLITE_ROW) {
    status = read_entry_row(query, &entry, connection_.options().check_leaves);
    if (status.ok() && whole && entry.seq != tree.size()) {
      status = Status::corruption(connection_.path() + ": entry " + std::to_string(tree.size()) +
                                      " is missing: entries were deleted",
                                  tree.size());
    }
    if (status.ok()) status = whole ? check_covered(entry, anchor) : check_included(entry, anchor);
    if (!status.ok()) return status;
    if (whole) tree.add(entry.leaf_hash);
    if (map_check.active) {
      claims_map::add_entry(&map_check.found, entry.kind, claims_map::base_leaf_hash(entry));
    }
    if (!to_the_end) continue;
    if (!visit(entry)) {
      to_the_end = false;
      if (!map_check.active) break;
    }
  }
  if ((to_the_end || map_check.active) && rc != SQLITE_DONE) {
    return connection_.error("cannot read the entries", rc);
  }
  if (claim_id) return map_status.ok() ? finish_claim_map(map_check) : map_status;
  return whole ? check_read_prefix(tree, anchor, to_the_end) : Status::success();
}

Status SqliteLedger::size(std::uint64_t* size) { return next_seq(size); }

Status SqliteLedger::publish_head(TreeHead* head) {
  if (connection_.options().read_only) {
    return Status::invalid_argument(connection_.path() +
                                    ": cannot publish a head: the ledger was opened read-only");
  }
  Status status = connection_.restore_full_sync();
  if (status.ok()) status = connection_.begin_immediate("cannot publish a head");
  if (!status.ok()) return status;
  TreeHead computed;
  merkle::Frontier tree;
  status = next_seq(&computed.size);
  if (status.ok()) status = tree_.load_frontier(computed.size, &tree);
  if (status.ok() && connection_.options().signer)
    status = verify_before_signing(*connection_.options().signer, tree);
  if (status.ok()) {
    computed.root = tree.root();
    computed.time = utc_now_iso8601();
    StatementReset reset(&insert_head_);
    insert_head_.bind_int64(1, static_cast<std::int64_t>(computed.size));
    insert_head_.bind_hash(2, computed.root);
    insert_head_.bind_text(3, computed.time);
    const int rc = insert_head_.step();
    if (rc != SQLITE_DONE) status = connection_.error("cannot publish a head", rc);
  }
  std::optional<Hash> map_root;
  if (status.ok()) {
    // A tree head belongs to no claim: its leaf carries the map root unchanged.
    map_root.emplace();
    Status relabelled;
    status = advance_claims_map(tree, {}, &*map_root, &relabelled);
  }
  if (status.ok()) {
    const std::string payload =
        canonical_json(nlohmann::json{{"size", computed.size}, {"root", to_hex(computed.root)}});
    const Hash leaf = merkle::leaf_hash(
        entry_bytes(computed.size, EntryKind::kTreeHead, "", computed.time, payload, &*map_root));
    status = insert_entry(computed.size, EntryKind::kTreeHead, "", computed.time, payload, Slot{},
                          map_root, leaf, &tree);
  }
  if (status.ok() && connection_.options().signer) {
    status = store_checkpoint(*connection_.options().signer, tree, computed.time, nullptr);
  }
  if (status.ok()) pending_map_ = CommittedMap{tree.size(), tree.root(), *map_root};
  if (status.ok()) status = connection_.commit("cannot publish a head");
  if (!status.ok()) {
    connection_.rollback();
    return status;
  }
  committed_map_ = pending_map_;
  status = record_signed();
  if (!status.ok()) return status;
  *head = computed;
  return Status::success();
}

Status SqliteLedger::stored_heads(std::vector<TreeHead>* heads) {
  heads->clear();
  StatementReset reset(&select_heads_);
  int rc;
  while ((rc = select_heads_.step()) == SQLITE_ROW) {
    TreeHead head;
    head.size = static_cast<std::uint64_t>(select_heads_.column_int64(0));
    if (!select_heads_.column_hash(1, &head.root)) {
      return Status::corruption(connection_.path() + ": stored head of size " +
                                std::to_string(head.size) + ": root is not 32 bytes");
    }
    head.time = std::string(select_heads_.column_text(2));
    heads->push_back(std::move(head));
  }
  if (rc != SQLITE_DONE) return connection_.error("cannot read the stored heads", rc);
  return Status::success();
}

}  // namespace internal

Status Ledger::open(const std::string& path, const Options& options,
                    std::unique_ptr<Ledger>* ledger) {
  return internal::SqliteLedger::open(path, options, ledger);
}

}  // namespace proofline::ledger
