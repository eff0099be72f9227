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
#include "src/ledger/utc_time.h"

namespace proofline::ledger {
namespace internal {
namespace {

constexpr char kEntryColumns[] = "seq, kind, claim_id, time, payload, leaf_hash";

// Binds `slot` to parameter `index` of `statement` for the entry at `seq`.
void bind_slot(Statement* statement, int index, const Slot& slot, std::uint64_t seq) {
  switch (slot.type) {
    case Slot::Type::kNull:
      statement->BindNull(index);
      return;
    case Slot::Type::kVersion:
      statement->BindInt64(index, slot.version);
      return;
    case Slot::Type::kJobKey:
      statement->BindText(index, slot.job_key);
      return;
    case Slot::Type::kMinusSeq:
      statement->BindInt64(index, -1 - static_cast<std::int64_t>(seq));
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
  if (errnum == ENOENT || errnum == ENOTDIR) return Status::NotFound(message);
  return Status::IoError(message);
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
    status = Status::IoError(path + ": cannot create the ledger: " + error);
  } else if (::link(temp.c_str(), path.c_str()) != 0 && errno != EEXIST) {
    status = os_error(path + ": cannot create the ledger", errno);
  }
  ::unlink(temp.c_str());
  return status;
}

}  // namespace

SqliteLedger::SqliteLedger(std::string path, const Options& options)
    : path_(std::move(path)), options_(options) {}

Status SqliteLedger::Open(const std::string& path, const Options& options,
                          std::unique_ptr<Ledger>* ledger) {
  struct stat info {};
  const bool exists = ::stat(path.c_str(), &info) == 0;
  if (exists && S_ISDIR(info.st_mode)) {
    return Status::InvalidArgument(path + ": not a proofline ledger (it is a directory)");
  }
  // SQLite would take an empty file for a new database and write a fresh ledger
  // into it: a ledger truncated to nothing must not quietly start again.
  if (exists && S_ISREG(info.st_mode) && info.st_size == 0) {
    return Status::InvalidArgument(path +
                                   ": not a proofline ledger (an empty file, 0 bytes): a truncated "
                                   "ledger is not re-created; restore it from a copy, or move it "
                                   "away to start a new ledger");
  }
  if (!exists && (options.read_only || !options.create_if_missing)) {
    return Status::NotFound(path + ": no ledger here (the file does not exist)");
  }
  std::unique_ptr<SqliteLedger> opened(new SqliteLedger(path, options));
  if (!options.read_only) {
    Status writable = opened->CheckWritable();
    if (!writable.ok()) return writable;
  }
  if (!exists) {
    Status created = create_atomically(path);
    if (!created.ok()) return created;
  }
  Status status = opened->Connect(/*immutable=*/false);
  // A reader of a WAL file needs its -shm beside it; in a directory it cannot
  // write, nobody can be writing either, so the file is read as immutable.
  if (!status.ok() && options.read_only && status.IsIoError()) {
    status = opened->Connect(/*immutable=*/true);
  }
  if (!status.ok()) return status;
  // Nothing is written to a file until it is known to be an empty database or
  // a ledger: another program's database is refused untouched.
  std::int64_t objects = 0;
  status = opened->CountSchemaObjects(&objects);
  if (!status.ok()) return status;
  if (objects == 0) {
    if (options.read_only || !options.create_if_missing) {
      return Status::InvalidArgument(path + ": not a proofline ledger (an empty database)");
    }
    status = opened->CreateSchemaIfEmpty();
    if (!status.ok()) return status;
  }
  status = opened->CheckSchema();
  if (!status.ok()) return status;
  if (!options.read_only) {
    status = opened->Exec("PRAGMA journal_mode=WAL", "cannot switch to WAL");
    if (!status.ok()) return status;
    if (opened->schema_version_ < kSchemaVersion) status = opened->MigrateFromV2();
    if (!status.ok()) return status;
  }
  status = opened->Prepare();
  if (!status.ok()) return status;
  *ledger = std::move(opened);
  return Status::OK();
}

Status SqliteLedger::CheckWritable() const {
  if (::access(path_.c_str(), F_OK) == 0) {
    if (::access(path_.c_str(), W_OK) != 0) {
      return Status::IoError(path_ + ": cannot write to the ledger: the file is read-only");
    }
  }
  const std::string directory = directory_of(path_);
  if (::access(directory.c_str(), W_OK) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) {
      return Status::NotFound(path_ + ": no directory " + directory + " to create the ledger in");
    }
    return Status::IoError(path_ + ": cannot write to the ledger: directory " + directory +
                           " is not writable (the journal lives beside the file)");
  }
  return Status::OK();
}

Status SqliteLedger::Connect(bool immutable) {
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
  if (rc != SQLITE_OK) return Error("cannot open", rc);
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
    return Status::InvalidArgument(path_ + ": not a proofline ledger (not an SQLite database)");
  }
  if (probe_rc != SQLITE_OK) return Error("cannot read", probe_rc);

  if (!options_.read_only && sqlite3_db_readonly(db_.get(), "main") == 1) {
    return Status::IoError(path_ + ": cannot write to the ledger: the file is read-only");
  }
  if (!options_.read_only) {
    Status status = Exec("PRAGMA synchronous=FULL", "cannot configure");
    // The default page cache (2 MiB) holds less than a batch of appends touches in
    // the entries table and its indexes (a miss is a read, an overflow a spill into
    // the WAL mid-transaction). Readers keep the default: a scan gains nothing.
    if (status.ok()) status = Exec("PRAGMA cache_size=-32768", "cannot configure");
    if (!status.ok()) return status;
    if (options_.max_page_count > 0) {
      const std::string pragma = "PRAGMA max_page_count=" + std::to_string(options_.max_page_count);
      status = Exec(pragma.c_str(), "cannot configure");
      if (!status.ok()) return status;
    }
  }
  return Status::OK();
}

Status SqliteLedger::CountSchemaObjects(std::int64_t* objects) {
  sqlite3_stmt* count = nullptr;
  int rc = sqlite3_prepare_v2(db_.get(), "SELECT count(*) FROM sqlite_master", -1, &count, nullptr);
  if (rc == SQLITE_OK && (rc = sqlite3_step(count)) == SQLITE_ROW) {
    *objects = sqlite3_column_int64(count, 0);
    rc = SQLITE_OK;
  }
  sqlite3_finalize(count);
  return rc == SQLITE_OK ? Status::OK() : Error("cannot read", rc);
}

Status SqliteLedger::CreateSchemaIfEmpty() {
  // WAL must be chosen outside a transaction, and before the first table.
  Status status = Exec("PRAGMA journal_mode=WAL", "cannot switch to WAL");
  if (!status.ok()) return status;
  status = BeginImmediate("cannot create the ledger");
  if (!status.ok()) return status;
  // Several processes may create the same new file at once; the one that takes
  // the write lock first writes the schema, the others find it there.
  std::int64_t objects = -1;
  status = CountSchemaObjects(&objects);
  if (!status.ok()) {
    Rollback();
    return status;
  }
  if (objects == 0) {
    status = Exec(kSchemaSql, "cannot create the ledger");
    if (!status.ok()) {
      Rollback();
      return status;
    }
  }
  return Commit("cannot create the ledger");
}

Status SqliteLedger::CheckSchema() {
  const std::string not_a_ledger = path_ + ": not a proofline ledger";
  sqlite3_stmt* query = nullptr;
  std::int64_t application_id = 0;
  if (sqlite3_prepare_v2(db_.get(), "PRAGMA application_id", -1, &query, nullptr) == SQLITE_OK &&
      sqlite3_step(query) == SQLITE_ROW) {
    application_id = sqlite3_column_int64(query, 0);
  }
  sqlite3_finalize(query);
  if (application_id != kApplicationId) {
    return Status::InvalidArgument(not_a_ledger +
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
  if (rc != SQLITE_DONE && (rc & 0xff) != SQLITE_ERROR) return Error("cannot read", rc);
  if (magic != kMagic) {
    return Status::InvalidArgument(not_a_ledger + " (no proofline meta table)");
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
    return Status::InvalidArgument(path_ +
                                   ": damaged ledger: expected a positive schema_version, found '" +
                                   version_text + "'");
  }
  if (version < kOldestReadableSchemaVersion) {
    return Status::NotSupported(
        path_ + ": ledger schema version " + std::to_string(version) + " predates version " +
        std::to_string(kOldestReadableSchemaVersion) +
        ", whose schema enforces one registration per claim, versions in order and one "
        "decisive verdict per job; keep this file as a record (the older proofline still "
        "verifies it) and register the claims into a new ledger");
  }
  if (version > kSchemaVersion) {
    return Status::NotSupported(path_ + ": ledger schema version " + std::to_string(version) +
                                " is newer than this build reads (" +
                                std::to_string(kSchemaVersion) + "); use a newer proofline");
  }
  schema_version_ = version;
  return Status::OK();
}

Status SqliteLedger::Prepare() {
  const std::string columns = kEntryColumns;
  // A version-2 file is only ever read (a writer migrated it at Open): it has no
  // slot column, and ForEach of a claim selects the same entries through its own
  // claim index (entries_by_claim, every entry of every claim).
  const bool version_2 = schema_version_ == 2;
  struct {
    Statement* statement;
    std::string sql;
  } const statements[] = {
      {&insert_entry_, version_2 ? ""
                                 : "INSERT INTO entries (" + columns +
                                       ", slot) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"},
      {&next_seq_, "SELECT COALESCE(MAX(seq) + 1, 0) FROM entries"},
      {&select_entry_, "SELECT " + columns + " FROM entries WHERE seq = ?1"},
      {&select_all_, "SELECT " + columns + " FROM entries ORDER BY seq"},
      {&select_by_claim_, "SELECT " + columns + " FROM entries WHERE claim_id = ?1 ORDER BY seq"},
      {&select_claim_and_jobs_,
       "SELECT " + columns + " FROM entries WHERE claim_id = ?1 AND " +
           (version_2 ? "(kind <> 'verdict' OR json_extract(payload, '$.inputs_key') IS NOT NULL)"
                      : "slot IS NOT NULL") +
           " ORDER BY seq"},
      {&select_range_,
       "SELECT " + columns + " FROM entries WHERE seq >= ?1 AND seq < ?2 ORDER BY seq"},
      {&insert_head_, "INSERT INTO tree_heads (size, root, time) VALUES (?1, ?2, ?3)"},
      {&select_heads_, "SELECT size, root, time FROM tree_heads ORDER BY size"},
  };
  for (const auto& [statement, sql] : statements) {
    if (sql.empty()) continue;
    const int rc = statement->Prepare(db_.get(), sql);
    if (rc != SQLITE_OK) {
      return Status::Corruption(path_ + ": damaged ledger schema: " + sqlite3_errmsg(db_.get()));
    }
  }
  Status status = PrepareTree();
  return status.ok() ? PrepareLeases() : status;
}

Status SqliteLedger::Error(const std::string& what, int rc) const {
  std::string message = path_ + ": " + what + ": ";
  message += db_ ? sqlite3_errmsg(db_.get()) : sqlite3_errstr(rc);
  switch (rc & 0xff) {
    case SQLITE_CORRUPT:
      return Status::Corruption(message + " (the file is damaged or truncated)");
    case SQLITE_NOTADB:
      return Status::InvalidArgument(message + " (not a proofline ledger)");
    case SQLITE_CONSTRAINT:
      return Status::Conflict(message + " (refused by the ledger's integrity constraints)");
    case SQLITE_TOOBIG:
      return Status::InvalidArgument(message + " (larger than SQLite stores)");
    case SQLITE_FULL:
      return Status::IoError(message + "; nothing was written");
    case SQLITE_READONLY:
      return Status::IoError(message + " (the ledger is read-only)");
    default:
      // SQLITE_IOERR_*, SQLITE_PERM, SQLITE_CANTOPEN (the file exists: Open says
      // NotFound before SQLite sees a missing one), SQLITE_BUSY after the timeout,
      // SQLITE_NOMEM and anything else: the system failed, not the caller.
      return Status::IoError(message);
  }
}

Status SqliteLedger::Exec(const char* sql, const std::string& what) {
  const int rc = sqlite3_exec(db_.get(), sql, nullptr, nullptr, nullptr);
  return rc == SQLITE_OK ? Status::OK() : Error(what, rc);
}

Status SqliteLedger::BeginImmediate(const std::string& what) {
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
    if (rc == SQLITE_OK) return Status::OK();
    if (!is_busy(rc) || Clock::now() >= deadline) return Error(what, rc);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us / 2 + jitter() % delay_us));
    delay_us = std::min(delay_us * 2, 20000);
  }
}

Status SqliteLedger::Commit(const std::string& what) {
  for (int attempt = 0;; ++attempt) {
    const int rc = sqlite3_exec(db_.get(), "COMMIT", nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK) return Status::OK();
    // A busy COMMIT leaves the transaction open and may be retried.
    if (!is_busy(rc) || attempt >= 1000) {
      Status status = Error(what, rc);
      Rollback();
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void SqliteLedger::Rollback() {
  if (sqlite3_get_autocommit(db_.get()) == 0) {
    sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

Status SqliteLedger::NextSeq(std::uint64_t* seq) {
  StatementReset reset(&next_seq_);
  const int rc = next_seq_.Step();
  if (rc != SQLITE_ROW) return Error("cannot read the last entry", rc);
  *seq = static_cast<std::uint64_t>(next_seq_.ColumnInt64(0));
  return Status::OK();
}

Status SqliteLedger::InsertEntry(std::uint64_t seq, EntryKind kind, const std::string& claim_id,
                                 const std::string& time, const std::string& canonical_payload,
                                 const Slot& slot, merkle::Frontier* tree) {
  const Hash leaf = merkle::leaf_hash(entry_bytes(seq, kind, claim_id, time, canonical_payload));
  StatementReset reset(&insert_entry_);
  insert_entry_.BindInt64(1, static_cast<std::int64_t>(seq));
  insert_entry_.BindText(2, to_string(kind));
  insert_entry_.BindText(3, claim_id);
  insert_entry_.BindText(4, time);
  insert_entry_.BindText(5, canonical_payload);
  insert_entry_.BindHash(6, leaf);
  bind_slot(&insert_entry_, 7, slot, seq);
  const int rc = insert_entry_.Step();
  if (rc != SQLITE_DONE) return Error("cannot append entry " + std::to_string(seq), rc);
  return AddLeaf(tree, leaf);
}

Status SqliteLedger::AppendCanonical(const std::vector<Prepared>& entries,
                                     std::vector<std::uint64_t>* seqs,
                                     const std::function<Status()>& also) {
  if (options_.read_only) {
    return Status::InvalidArgument(path_ + ": cannot append: the ledger was opened read-only");
  }
  Status status = RestoreFullSync();
  if (!status.ok()) return status;
  status = BeginImmediate("cannot append");
  if (!status.ok()) return status;
  std::uint64_t next = 0;
  status = NextSeq(&next);
  merkle::Frontier tree;
  if (status.ok()) status = LoadFrontier(next, &tree);
  if (status.ok() && options_.signer) status = VerifyBeforeSigning(*options_.signer, tree);
  std::vector<std::uint64_t> assigned;
  assigned.reserve(entries.size());
  // One transaction is one instant: every entry of a batch gets the same time.
  const std::string time = utc_now_iso8601();
  for (std::size_t i = 0; status.ok() && i < entries.size(); ++i) {
    const Prepared& entry = entries[i];
    status = InsertEntry(next, entry.entry->kind, entry.entry->claim_id, time, entry.payload,
                         entry.slot, &tree);
    assigned.push_back(next++);
  }
  if (status.ok() && also) status = also();
  if (status.ok() && options_.signer)
    status = StoreCheckpoint(*options_.signer, tree, time, nullptr);
  if (status.ok()) status = Commit("cannot append");
  if (!status.ok()) {
    Rollback();
    return status;
  }
  status = RecordSigned();
  if (!status.ok()) return status;
  if (seqs != nullptr) *seqs = std::move(assigned);
  return Status::OK();
}

Status SqliteLedger::Append(const NewEntry& entry, std::uint64_t* seq) {
  std::vector<std::uint64_t> seqs;
  Status status = AppendBatch({entry}, &seqs);
  if (status.ok() && seq != nullptr) *seq = seqs.front();
  return status;
}

Status SqliteLedger::CanonicalizeBatch(const std::vector<NewEntry>& entries,
                                       std::vector<Prepared>* prepared) const {
  prepared->reserve(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const NewEntry& entry = entries[i];
    const auto where = [&] {
      return path_ + ": cannot append entry " + std::to_string(i) + " of the batch";
    };
    if (entry.kind == EntryKind::kTreeHead) {
      return Status::InvalidArgument(where() + ": tree_head entries are written by PublishHead");
    }
    // A tile entry is at most 65 535 bytes (c2sp.org/tlog-tiles); the leaf holds
    // the claim id and fixed-size fields, so the claim id bounds it.
    if (entry.claim_id.size() > 64000) {
      return Status::InvalidArgument(where() + ": claim id longer than 64 000 bytes");
    }
    try {
      check_leaf_text(entry.claim_id);
      prepared->push_back({&entry, canonical_json(entry.payload), slot_of(entry)});
    } catch (const std::invalid_argument& error) {
      return Status::InvalidArgument(where() + ": " + error.what());
    }
  }
  return Status::OK();
}

Status SqliteLedger::AppendBatch(const std::vector<NewEntry>& entries,
                                 std::vector<std::uint64_t>* seqs) {
  std::vector<Prepared> prepared;
  // Bad input is refused before the transaction starts, so nothing is half-written.
  Status status = CanonicalizeBatch(entries, &prepared);
  if (!status.ok()) return status;
  if (entries.empty()) {
    if (seqs != nullptr) seqs->clear();
    return Status::OK();
  }
  return AppendCanonical(prepared, seqs);
}

Status SqliteLedger::CheckLeaf(const Entry& entry) const {
  const std::string where = path_ + ": entry " + std::to_string(entry.seq);
  Hash recomputed{};
  try {
    recomputed = merkle::leaf_hash(
        entry_bytes(entry.seq, entry.kind, entry.claim_id, entry.time, entry.payload));
  } catch (const std::invalid_argument&) {
    return Status::Corruption(where + ": fields are not valid UTF-8 (edited)", entry.seq);
  }
  if (recomputed != entry.leaf_hash) {
    return Status::Corruption(
        where + ": leaf hash does not match its contents (payload or fields edited)", entry.seq);
  }
  return Status::OK();
}

Status SqliteLedger::ReadEntryRow(const Statement& row, Entry* entry, bool check_leaf) const {
  entry->seq = static_cast<std::uint64_t>(row.ColumnInt64(0));
  const std::string_view kind = row.ColumnText(1);
  const std::optional<EntryKind> parsed = parse_entry_kind(std::string(kind));
  if (!parsed) {
    return Status::Corruption(path_ + ": entry " + std::to_string(entry->seq) + ": unknown kind '" +
                                  std::string(kind) + "'",
                              entry->seq);
  }
  entry->kind = *parsed;
  // assign() reuses the strings' capacity when one Entry visits many rows.
  entry->claim_id.assign(row.ColumnText(2));
  entry->time.assign(row.ColumnText(3));
  entry->payload.assign(row.ColumnText(4));
  if (!row.ColumnHash(5, &entry->leaf_hash)) {
    return Status::Corruption(
        path_ + ": entry " + std::to_string(entry->seq) + ": stored leaf hash is not 32 bytes",
        entry->seq);
  }
  return check_leaf ? CheckLeaf(*entry) : Status::OK();
}

Status SqliteLedger::Get(std::uint64_t seq, Entry* entry) {
  StatementReset reset(&select_entry_);
  select_entry_.BindInt64(1, static_cast<std::int64_t>(seq));
  const int rc = select_entry_.Step();
  if (rc == SQLITE_DONE) {
    return Status::NotFound(path_ + ": no entry " + std::to_string(seq));
  }
  if (rc != SQLITE_ROW) return Error("cannot read entry " + std::to_string(seq), rc);
  return ReadEntryRow(select_entry_, entry, options_.check_leaves);
}

Status SqliteLedger::ForEach(const std::function<bool(const Entry&)>& visit,
                             const std::optional<std::string>& claim_id, ClaimEntries which) {
  Statement& query = !claim_id                              ? select_all_
                     : which == ClaimEntries::kClaimAndJobs ? select_claim_and_jobs_
                                                            : select_by_claim_;
  StatementReset reset(&query);
  if (claim_id) query.BindText(1, *claim_id);
  Entry entry;
  int rc;
  while ((rc = query.Step()) == SQLITE_ROW) {
    Status status = ReadEntryRow(query, &entry, options_.check_leaves);
    if (!status.ok()) return status;
    if (!visit(entry)) return Status::OK();
  }
  if (rc != SQLITE_DONE) return Error("cannot read the entries", rc);
  return Status::OK();
}

Status SqliteLedger::Size(std::uint64_t* size) { return NextSeq(size); }

Status SqliteLedger::PublishHead(TreeHead* head) {
  if (options_.read_only) {
    return Status::InvalidArgument(path_ +
                                   ": cannot publish a head: the ledger was opened read-only");
  }
  Status status = RestoreFullSync();
  if (status.ok()) status = BeginImmediate("cannot publish a head");
  if (!status.ok()) return status;
  TreeHead computed;
  merkle::Frontier tree;
  status = NextSeq(&computed.size);
  if (status.ok()) status = LoadFrontier(computed.size, &tree);
  if (status.ok() && options_.signer) status = VerifyBeforeSigning(*options_.signer, tree);
  if (status.ok()) {
    computed.root = tree.Root();
    computed.time = utc_now_iso8601();
    StatementReset reset(&insert_head_);
    insert_head_.BindInt64(1, static_cast<std::int64_t>(computed.size));
    insert_head_.BindHash(2, computed.root);
    insert_head_.BindText(3, computed.time);
    const int rc = insert_head_.Step();
    if (rc != SQLITE_DONE) status = Error("cannot publish a head", rc);
  }
  if (status.ok()) {
    const nlohmann::json payload = {{"size", computed.size}, {"root", to_hex(computed.root)}};
    status = InsertEntry(computed.size, EntryKind::kTreeHead, "", computed.time,
                         canonical_json(payload), Slot{}, &tree);
  }
  if (status.ok() && options_.signer) {
    status = StoreCheckpoint(*options_.signer, tree, computed.time, nullptr);
  }
  if (status.ok()) status = Commit("cannot publish a head");
  if (!status.ok()) {
    Rollback();
    return status;
  }
  status = RecordSigned();
  if (!status.ok()) return status;
  *head = computed;
  return Status::OK();
}

Status SqliteLedger::StoredHeads(std::vector<TreeHead>* heads) {
  heads->clear();
  StatementReset reset(&select_heads_);
  int rc;
  while ((rc = select_heads_.Step()) == SQLITE_ROW) {
    TreeHead head;
    head.size = static_cast<std::uint64_t>(select_heads_.ColumnInt64(0));
    if (!select_heads_.ColumnHash(1, &head.root)) {
      return Status::Corruption(path_ + ": stored head of size " + std::to_string(head.size) +
                                ": root is not 32 bytes");
    }
    head.time = std::string(select_heads_.ColumnText(2));
    heads->push_back(std::move(head));
  }
  if (rc != SQLITE_DONE) return Error("cannot read the stored heads", rc);
  return Status::OK();
}

}  // namespace internal

Status Ledger::Open(const std::string& path, const Options& options,
                    std::unique_ptr<Ledger>* ledger) {
  return internal::SqliteLedger::Open(path, options, ledger);
}

}  // namespace proofline::ledger
