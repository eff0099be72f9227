#include "src/ledger/sqlite_ledger.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <random>
#include <stdexcept>
#include <thread>

#include "ledger_schema_sql.h"
#include "src/common/canonical_json.h"
#include "src/ledger/merkle.h"
#include "src/ledger/migration.h"
#include "src/ledger/utc_time.h"

namespace proofline::ledger {
namespace internal {
namespace {

// The entry columns every read selects, the slot last (read_entry_row). A
// version-2 file has no slot column: its reads compute the slot its migration
// would store (migration.h).
std::string entry_columns(int schema_version) {
  return std::string("seq, kind, claim_id, time, payload, leaf_hash, ") +
         (schema_version == 2 ? std::string(kSchema3KeySql) + " AS slot" : "slot");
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

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// A file: URI for `path`, escaping the characters that URIs give a meaning.
std::string file_uri(const std::string& path, const char* query) {
  std::string uri = "file:";
  for (char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      static constexpr char kDigits[] = "0123456789ABCDEF";
      uri += '%';
      uri += kDigits[(static_cast<unsigned char>(c) >> 4) & 0xf];
      uri += kDigits[static_cast<unsigned char>(c) & 0xf];
    } else {
      uri += c;
    }
  }
  return uri + "?" + query;
}

// An OS call on the ledger's path failed: a path that is not there (or names no
// directory) is the caller's NotFound; every other errno (ENOSPC, EIO, EACCES,
// EROFS, ...) is the system failing, IoError.
Status os_error(const std::string& what, int errnum) {
  const std::string message = what + ": " + std::strerror(errnum);
  if (errnum == ENOENT || errnum == ENOTDIR) return Status::not_found(message);
  return Status::io_error(message);
}

bool is_busy(int rc) {
  const int primary = rc & 0xff;
  return primary == SQLITE_BUSY || primary == SQLITE_LOCKED;
}

// A new ledger appears whole: the schema is written into a temporary file beside
// `path`, which is then linked into place (link() fails if another process got
// there first, whose ledger is then used). So a file of 0 bytes at `path` is never
// one being created, and can be refused as truncated.
Status create_atomically(const std::string& path) {
  std::string temp = path + ".creating-XXXXXX";
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) return os_error(path + ": cannot create the ledger", errno);
  ::close(fd);
  sqlite3* raw = nullptr;
  int rc = sqlite3_open_v2(temp.c_str(), &raw, SQLITE_OPEN_READWRITE, nullptr);
  std::unique_ptr<sqlite3, DatabaseCloser> db(raw);
  std::string schema = std::string("BEGIN;") + kSchemaSql + ";COMMIT;";
  if (rc == SQLITE_OK) rc = sqlite3_exec(db.get(), schema.c_str(), nullptr, nullptr, nullptr);
  const std::string error = rc == SQLITE_OK ? "" : sqlite3_errmsg(db.get());
  db.reset();
  Status status;
  if (rc != SQLITE_OK) {
    status = Status::io_error(path + ": cannot create the ledger: " + error);
  } else if (::link(temp.c_str(), path.c_str()) != 0 && errno != EEXIST) {
    status = os_error(path + ": cannot create the ledger", errno);
  }
  ::unlink(temp.c_str());
  return status;
}

}  // namespace

SqliteLedger::SqliteLedger(std::string path, const Options& options)
    : path_(std::move(path)), options_(options) {}

Status SqliteLedger::open(const std::string& path, const Options& options,
                          std::unique_ptr<Ledger>* ledger) {
  struct stat info {};
  const bool exists = ::stat(path.c_str(), &info) == 0;
  if (exists && S_ISDIR(info.st_mode)) {
    return Status::invalid_argument(path + ": not a proofline ledger (it is a directory)");
  }
  // SQLite would take an empty file for a new database and write a fresh ledger
  // into it: a ledger truncated to nothing must not quietly start again.
  if (exists && S_ISREG(info.st_mode) && info.st_size == 0) {
    return Status::invalid_argument(
        path +
        ": not a proofline ledger (an empty file, 0 bytes): a truncated "
        "ledger is not re-created; restore it from a copy, or move it "
        "away to start a new ledger");
  }
  if (!exists && (options.read_only || !options.create_if_missing)) {
    return Status::not_found(path + ": no ledger here (the file does not exist)");
  }
  std::unique_ptr<SqliteLedger> opened(new SqliteLedger(path, options));
  if (!options.read_only) {
    Status writable = opened->check_writable();
    if (!writable.ok()) return writable;
  }
  if (!exists) {
    Status created = create_atomically(path);
    if (!created.ok()) return created;
  }
  Status status = opened->connect(/*immutable=*/false);
  // A reader of a WAL file needs its -shm beside it; in a directory it cannot
  // write, nobody can be writing either, so the file is read as immutable.
  if (!status.ok() && options.read_only && status.is_io_error()) {
    status = opened->connect(/*immutable=*/true);
  }
  if (!status.ok()) return status;
  // Nothing is written to a file until it is known to be an empty database or
  // a ledger: another program's database is refused untouched.
  std::int64_t objects = 0;
  status = opened->count_schema_objects(&objects);
  if (!status.ok()) return status;
  if (objects == 0) {
    if (options.read_only || !options.create_if_missing) {
      return Status::invalid_argument(path + ": not a proofline ledger (an empty database)");
    }
    status = opened->create_schema_if_empty();
    if (!status.ok()) return status;
  }
  status = opened->check_schema();
  if (!status.ok()) return status;
  if (!options.read_only) {
    status = opened->exec("PRAGMA journal_mode=WAL", "cannot switch to WAL");
    if (!status.ok()) return status;
    if (opened->schema_version_ < kSchemaVersion) status = opened->migrate();
    if (!status.ok()) return status;
  }
  status = opened->prepare();
  if (!status.ok()) return status;
  *ledger = std::move(opened);
  return Status::success();
}

Status SqliteLedger::check_writable() const {
  if (::access(path_.c_str(), F_OK) == 0) {
    if (::access(path_.c_str(), W_OK) != 0) {
      return Status::io_error(path_ + ": cannot write to the ledger: the file is read-only");
    }
  }
  const std::string directory = directory_of(path_);
  if (::access(directory.c_str(), W_OK) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) {
      return Status::not_found(path_ + ": no directory " + directory + " to create the ledger in");
    }
    return Status::io_error(path_ + ": cannot write to the ledger: directory " + directory +
                            " is not writable (the journal lives beside the file)");
  }
  return Status::success();
}

Status SqliteLedger::connect(bool immutable) {
  db_.reset();
  // A Ledger object is not shared between threads, so SQLite's own mutexes
  // would only cost time.
  int flags = SQLITE_OPEN_NOMUTEX;
  flags |= options_.read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (!options_.read_only && options_.create_if_missing) flags |= SQLITE_OPEN_CREATE;
  sqlite3* raw = nullptr;
  const int rc =
      immutable
          ? sqlite3_open_v2(file_uri(path_, "immutable=1").c_str(), &raw,
                            SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX, nullptr)
          : sqlite3_open_v2(path_.c_str(), &raw, flags, nullptr);
  db_.reset(raw);
  if (rc != SQLITE_OK) return error("cannot open", rc);
  sqlite3_extended_result_codes(db_.get(), 1);
  sqlite3_busy_timeout(db_.get(), options_.busy_timeout_ms);

  // Reading the schema is the first access to the file: a file that is not a
  // database is found here.
  sqlite3_stmt* probe = nullptr;
  int probe_rc =
      sqlite3_prepare_v2(db_.get(), "SELECT count(*) FROM sqlite_master", -1, &probe, nullptr);
  if (probe_rc == SQLITE_OK) {
    probe_rc = sqlite3_step(probe);
    if (probe_rc == SQLITE_ROW) probe_rc = SQLITE_OK;
  }
  sqlite3_finalize(probe);
  if ((probe_rc & 0xff) == SQLITE_NOTADB) {
    return Status::invalid_argument(path_ + ": not a proofline ledger (not an SQLite database)");
  }
  if (probe_rc != SQLITE_OK) return error("cannot read", probe_rc);

  if (!options_.read_only && sqlite3_db_readonly(db_.get(), "main") == 1) {
    return Status::io_error(path_ + ": cannot write to the ledger: the file is read-only");
  }
  if (!options_.read_only) {
    Status status = exec("PRAGMA synchronous=FULL", "cannot configure");
    // The default page cache (2 MiB) holds less than a batch of appends touches in
    // the entries table and its indexes (a miss is a read, an overflow a spill into
    // the WAL mid-transaction). Readers keep the default: a scan gains nothing.
    if (status.ok()) status = exec("PRAGMA cache_size=-32768", "cannot configure");
    if (!status.ok()) return status;
    if (options_.max_page_count > 0) {
      const std::string pragma = "PRAGMA max_page_count=" + std::to_string(options_.max_page_count);
      status = exec(pragma.c_str(), "cannot configure");
      if (!status.ok()) return status;
    }
  }
  return Status::success();
}

Status SqliteLedger::count_schema_objects(std::int64_t* objects) {
  sqlite3_stmt* count = nullptr;
  int rc = sqlite3_prepare_v2(db_.get(), "SELECT count(*) FROM sqlite_master", -1, &count, nullptr);
  if (rc == SQLITE_OK && (rc = sqlite3_step(count)) == SQLITE_ROW) {
    *objects = sqlite3_column_int64(count, 0);
    rc = SQLITE_OK;
  }
  sqlite3_finalize(count);
  return rc == SQLITE_OK ? Status::success() : error("cannot read", rc);
}

Status SqliteLedger::create_schema_if_empty() {
  // WAL must be chosen outside a transaction, and before the first table.
  Status status = exec("PRAGMA journal_mode=WAL", "cannot switch to WAL");
  if (!status.ok()) return status;
  status = begin_immediate("cannot create the ledger");
  if (!status.ok()) return status;
  // Several processes may create the same new file at once; the one that takes
  // the write lock first writes the schema, the others find it there.
  std::int64_t objects = -1;
  status = count_schema_objects(&objects);
  if (!status.ok()) {
    rollback();
    return status;
  }
  if (objects == 0) {
    status = exec(kSchemaSql, "cannot create the ledger");
    if (!status.ok()) {
      rollback();
      return status;
    }
  }
  return commit("cannot create the ledger");
}

Status SqliteLedger::check_schema() {
  const std::string not_a_ledger = path_ + ": not a proofline ledger";
  sqlite3_stmt* query = nullptr;
  std::int64_t application_id = 0;
  if (sqlite3_prepare_v2(db_.get(), "PRAGMA application_id", -1, &query, nullptr) == SQLITE_OK &&
      sqlite3_step(query) == SQLITE_ROW) {
    application_id = sqlite3_column_int64(query, 0);
  }
  sqlite3_finalize(query);
  if (application_id != kApplicationId) {
    return Status::invalid_argument(not_a_ledger +
                                    " (an SQLite database without the proofline application id)");
  }

  std::string magic;
  std::string version_text;
  int rc = sqlite3_prepare_v2(db_.get(), "SELECT key, value FROM meta", -1, &query, nullptr);
  if (rc == SQLITE_OK) {
    while ((rc = sqlite3_step(query)) == SQLITE_ROW) {
      const char* key = reinterpret_cast<const char*>(sqlite3_column_text(query, 0));
      const char* value = reinterpret_cast<const char*>(sqlite3_column_text(query, 1));
      if (key == nullptr || value == nullptr) continue;
      if (std::string(key) == "magic") magic = value;
      if (std::string(key) == "schema_version") version_text = value;
    }
  }
  sqlite3_finalize(query);
  if (rc != SQLITE_DONE && (rc & 0xff) != SQLITE_ERROR) return error("cannot read", rc);
  if (magic != kMagic) {
    return Status::invalid_argument(not_a_ledger + " (no proofline meta table)");
  }
  int version = 0;
  try {
    std::size_t used = 0;
    version = std::stoi(version_text, &used);
    if (used != version_text.size()) version = 0;
  } catch (const std::exception&) {
    version = 0;
  }
  if (version < 1) {
    return Status::invalid_argument(
        path_ + ": damaged ledger: expected a positive schema_version, found '" + version_text +
        "'");
  }
  if (version < kOldestReadableSchemaVersion) {
    return Status::not_supported(
        path_ + ": ledger schema version " + std::to_string(version) + " predates version " +
        std::to_string(kOldestReadableSchemaVersion) +
        ", whose schema enforces one registration per claim, versions in order and one "
        "decisive verdict per job; keep this file as a record (the older proofline still "
        "verifies it) and register the claims into a new ledger");
  }
  if (version > kSchemaVersion) {
    return Status::not_supported(path_ + ": ledger schema version " + std::to_string(version) +
                                 " is newer than this build reads (" +
                                 std::to_string(kSchemaVersion) + "); use a newer proofline");
  }
  schema_version_ = version;
  return Status::success();
}

Status SqliteLedger::prepare() {
  const std::string columns = entry_columns(schema_version_);
  // A file of schema 2 or 3 is only ever read (a writer migrated it at open). Its
  // claim index holds the entries of a claim but verdicts without an inputs_key
  // (schema 2: entries_by_claim holds every entry, and the query leaves those out).
  std::string claim_and_jobs = "claim_id = ?1";
  if (schema_version_ == 2) {
    claim_and_jobs +=
        " AND (kind <> 'verdict' OR json_extract(payload, '$.inputs_key') IS NOT NULL)";
  } else if (schema_version_ == 3) {
    claim_and_jobs += " AND slot IS NOT NULL";
  }
  struct {
    Statement* statement;
    std::string sql;
  } const statements[] = {
      {&insert_entry_, schema_version_ < kSchemaVersion
                           ? ""
                           : "INSERT INTO entries (seq, kind, claim_id, time, payload, leaf_hash, "
                             "slot) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"},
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
    const int rc = statement->prepare(db_.get(), sql);
    if (rc != SQLITE_OK) {
      return Status::corruption(path_ + ": damaged ledger schema: " + sqlite3_errmsg(db_.get()));
    }
  }
  return prepare_tree();
}

Status SqliteLedger::error(const std::string& what, int rc) const {
  std::string message = path_ + ": " + what + ": ";
  message += db_ ? sqlite3_errmsg(db_.get()) : sqlite3_errstr(rc);
  switch (rc & 0xff) {
    case SQLITE_CORRUPT:
      return Status::corruption(message + " (the file is damaged or truncated)");
    case SQLITE_NOTADB:
      return Status::invalid_argument(message + " (not a proofline ledger)");
    case SQLITE_CONSTRAINT:
      return Status::conflict(message + " (refused by the ledger's integrity constraints)");
    case SQLITE_TOOBIG:
      return Status::invalid_argument(message + " (larger than SQLite stores)");
    case SQLITE_FULL:
      return Status::io_error(message + "; nothing was written");
    case SQLITE_READONLY:
      return Status::io_error(message + " (the ledger is read-only)");
    default:
      // SQLITE_IOERR_*, SQLITE_PERM, SQLITE_CANTOPEN (the file exists: Open says
      // NotFound before SQLite sees a missing one), SQLITE_BUSY after the timeout,
      // SQLITE_NOMEM and anything else: the system failed, not the caller.
      return Status::io_error(message);
  }
}

Status SqliteLedger::exec(const char* sql, const std::string& what) {
  const int rc = sqlite3_exec(db_.get(), sql, nullptr, nullptr, nullptr);
  return rc == SQLITE_OK ? Status::success() : error(what, rc);
}

Status SqliteLedger::begin_immediate(const std::string& what) {
  // The busy handler covers most waits, but SQLite returns SQLITE_BUSY without
  // calling it in some WAL states (e.g. while another connection recovers the
  // WAL index), so a busy result is retried here until the timeout is spent.
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::milliseconds(options_.busy_timeout_ms);
  std::minstd_rand jitter(static_cast<unsigned>(::getpid()));
  int delay_us = 200;
  for (;;) {
    const int rc = sqlite3_exec(db_.get(), "BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK) return Status::success();
    if (!is_busy(rc) || Clock::now() >= deadline) return error(what, rc);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us / 2 + jitter() % delay_us));
    delay_us = std::min(delay_us * 2, 20000);
  }
}

Status SqliteLedger::commit(const std::string& what) {
  for (int attempt = 0;; ++attempt) {
    const int rc = sqlite3_exec(db_.get(), "COMMIT", nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK) return Status::success();
    // A busy COMMIT leaves the transaction open and may be retried.
    if (!is_busy(rc) || attempt >= 1000) {
      Status status = error(what, rc);
      rollback();
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void SqliteLedger::rollback() {
  if (sqlite3_get_autocommit(db_.get()) == 0) {
    sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

Status SqliteLedger::next_seq(std::uint64_t* seq) {
  StatementReset reset(&next_seq_);
  const int rc = next_seq_.step();
  if (rc != SQLITE_ROW) return error("cannot read the last entry", rc);
  *seq = static_cast<std::uint64_t>(next_seq_.column_int64(0));
  return Status::success();
}

Status SqliteLedger::insert_entry(std::uint64_t seq, EntryKind kind, const std::string& claim_id,
                                  const std::string& time, const std::string& canonical_payload,
                                  const Slot& slot, merkle::Frontier* tree) {
  const Hash leaf = merkle::leaf_hash(entry_bytes(seq, kind, claim_id, time, canonical_payload));
  StatementReset reset(&insert_entry_);
  insert_entry_.bind_int64(1, static_cast<std::int64_t>(seq));
  insert_entry_.bind_text(2, to_string(kind));
  insert_entry_.bind_text(3, claim_id);
  insert_entry_.bind_text(4, time);
  insert_entry_.bind_text(5, canonical_payload);
  insert_entry_.bind_hash(6, leaf);
  bind_slot(&insert_entry_, 7, slot);
  const int rc = insert_entry_.step();
  if (rc != SQLITE_DONE) return error("cannot append entry " + std::to_string(seq), rc);
  return add_leaf(tree, leaf);
}

Status SqliteLedger::append_canonical(const std::vector<Prepared>& entries,
                                      std::vector<std::uint64_t>* seqs,
                                      const std::function<Status()>& also) {
  if (options_.read_only) {
    return Status::invalid_argument(path_ + ": cannot append: the ledger was opened read-only");
  }
  Status status = restore_full_sync();
  if (!status.ok()) return status;
  status = begin_immediate("cannot append");
  if (!status.ok()) return status;
  std::uint64_t next = 0;
  status = next_seq(&next);
  merkle::Frontier tree;
  if (status.ok()) status = load_frontier(next, &tree);
  if (status.ok() && options_.signer) status = verify_before_signing(*options_.signer, tree);
  std::vector<std::uint64_t> assigned;
  assigned.reserve(entries.size());
  // One transaction is one instant: every entry of a batch gets the same time.
  const std::string time = utc_now_iso8601();
  for (std::size_t i = 0; status.ok() && i < entries.size(); ++i) {
    const Prepared& entry = entries[i];
    status = insert_entry(next, entry.entry->kind, entry.entry->claim_id, time, entry.payload,
                          entry.slot, &tree);
    assigned.push_back(next++);
  }
  if (status.ok() && also) status = also();
  if (status.ok() && options_.signer)
    status = store_checkpoint(*options_.signer, tree, time, nullptr);
  if (status.ok()) status = commit("cannot append");
  if (!status.ok()) {
    rollback();
    return status;
  }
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
      return path_ + ": cannot append entry " + std::to_string(i) + " of the batch";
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
      prepared->push_back({&entry, canonical_json(entry.payload), slot_of(entry)});
    } catch (const std::invalid_argument& error) {
      return Status::invalid_argument(where() + ": " + error.what());
    }
  }
  return Status::success();
}

Status SqliteLedger::append_batch(const std::vector<NewEntry>& entries,
                                  std::vector<std::uint64_t>* seqs) {
  std::vector<Prepared> prepared;
  // Bad input is refused before the transaction starts, so nothing is half-written.
  Status status = canonicalize_batch(entries, &prepared);
  if (!status.ok()) return status;
  if (entries.empty()) {
    if (seqs != nullptr) seqs->clear();
    return Status::success();
  }
  return append_canonical(prepared, seqs);
}

Status SqliteLedger::check_leaf(const Entry& entry) const {
  const std::string where = path_ + ": entry " + std::to_string(entry.seq);
  Hash recomputed{};
  try {
    recomputed = merkle::leaf_hash(
        entry_bytes(entry.seq, entry.kind, entry.claim_id, entry.time, entry.payload));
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
    return Status::corruption(path_ + ": entry " + std::to_string(entry->seq) + ": unknown kind '" +
                                  std::string(kind) + "'",
                              entry->seq);
  }
  entry->kind = *parsed;
  // assign() reuses the strings' capacity when one Entry visits many rows.
  entry->claim_id.assign(row.column_text(2));
  entry->time.assign(row.column_text(3));
  entry->payload.assign(row.column_text(4));
  if (!row.column_hash(5, &entry->leaf_hash)) {
    return Status::corruption(
        path_ + ": entry " + std::to_string(entry->seq) + ": stored leaf hash is not 32 bytes",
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
  return verify_leaf ? check_leaf(*entry) : Status::success();
}

Status SqliteLedger::get(std::uint64_t seq, Entry* entry) {
  ReadSnapshot snapshot(db_.get());
  ReadAnchor anchor;
  Status status = load_read_anchor(&anchor);
  if (!status.ok()) return status;
  StatementReset reset(&select_entry_);
  select_entry_.bind_int64(1, static_cast<std::int64_t>(seq));
  const int rc = select_entry_.step();
  if (rc == SQLITE_DONE) {
    return Status::not_found(path_ + ": no entry " + std::to_string(seq));
  }
  if (rc != SQLITE_ROW) return error("cannot read entry " + std::to_string(seq), rc);
  status = read_entry_row(select_entry_, entry, options_.check_leaves);
  return status.ok() ? check_included(*entry, anchor) : status;
}

Status SqliteLedger::for_each(const std::function<bool(const Entry&)>& visit,
                              const std::optional<std::string>& claim_id, ClaimEntries which) {
  // The anchor and the entries are one snapshot, whoever appends meanwhile.
  ReadSnapshot snapshot(db_.get());
  ReadAnchor anchor;
  Status status = load_read_anchor(&anchor);
  if (!status.ok()) return status;
  Statement& query = !claim_id                              ? select_all_
                     : which == ClaimEntries::kClaimAndJobs ? select_claim_and_jobs_
                                                            : select_by_claim_;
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
    status = read_entry_row(query, &entry, options_.check_leaves);
    if (status.ok() && whole && entry.seq != tree.size()) {
      status = Status::corruption(
          path_ + ": entry " + std::to_string(tree.size()) + " is missing: entries were deleted",
          tree.size());
    }
    if (status.ok()) status = whole ? check_covered(entry, anchor) : check_included(entry, anchor);
    if (!status.ok()) return status;
    if (whole) tree.add(entry.leaf_hash);
    if (!visit(entry)) {
      to_the_end = false;
      break;
    }
  }
  if (to_the_end && rc != SQLITE_DONE) return error("cannot read the entries", rc);
  return whole ? check_read_prefix(tree, anchor, to_the_end) : Status::success();
}

Status SqliteLedger::size(std::uint64_t* size) { return next_seq(size); }

Status SqliteLedger::publish_head(TreeHead* head) {
  if (options_.read_only) {
    return Status::invalid_argument(path_ +
                                    ": cannot publish a head: the ledger was opened read-only");
  }
  Status status = restore_full_sync();
  if (status.ok()) status = begin_immediate("cannot publish a head");
  if (!status.ok()) return status;
  TreeHead computed;
  merkle::Frontier tree;
  status = next_seq(&computed.size);
  if (status.ok()) status = load_frontier(computed.size, &tree);
  if (status.ok() && options_.signer) status = verify_before_signing(*options_.signer, tree);
  if (status.ok()) {
    computed.root = tree.root();
    computed.time = utc_now_iso8601();
    StatementReset reset(&insert_head_);
    insert_head_.bind_int64(1, static_cast<std::int64_t>(computed.size));
    insert_head_.bind_hash(2, computed.root);
    insert_head_.bind_text(3, computed.time);
    const int rc = insert_head_.step();
    if (rc != SQLITE_DONE) status = error("cannot publish a head", rc);
  }
  if (status.ok()) {
    const nlohmann::json payload = {{"size", computed.size}, {"root", to_hex(computed.root)}};
    status = insert_entry(computed.size, EntryKind::kTreeHead, "", computed.time,
                          canonical_json(payload), Slot{}, &tree);
  }
  if (status.ok() && options_.signer) {
    status = store_checkpoint(*options_.signer, tree, computed.time, nullptr);
  }
  if (status.ok()) status = commit("cannot publish a head");
  if (!status.ok()) {
    rollback();
    return status;
  }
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
      return Status::corruption(path_ + ": stored head of size " + std::to_string(head.size) +
                                ": root is not 32 bytes");
    }
    head.time = std::string(select_heads_.column_text(2));
    heads->push_back(std::move(head));
  }
  if (rc != SQLITE_DONE) return error("cannot read the stored heads", rc);
  return Status::success();
}

}  // namespace internal

Status Ledger::open(const std::string& path, const Options& options,
                    std::unique_ptr<Ledger>* ledger) {
  return internal::SqliteLedger::open(path, options, ledger);
}

}  // namespace proofline::ledger
