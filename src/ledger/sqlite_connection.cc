#include "src/ledger/sqlite_connection.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <random>
#include <stdexcept>
#include <thread>

#include "ledger_schema_sql.h"

namespace proofline::ledger::internal {
namespace {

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

Status Connection::open() {
  const std::string& path = path_;
  const Options& options = options_;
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
  if (!options.read_only) {
    Status writable = check_writable();
    if (!writable.ok()) return writable;
  }
  if (!exists) {
    Status created = create_atomically(path);
    if (!created.ok()) return created;
  }
  Status status = connect(/*immutable=*/false);
  // A reader of a WAL file needs its -shm beside it; in a directory it cannot
  // write, nobody can be writing either, so the file is read as immutable.
  if (!status.ok() && options.read_only && status.is_io_error()) {
    status = connect(/*immutable=*/true);
  }
  if (!status.ok()) return status;
  // Nothing is written to a file until it is known to be an empty database or
  // a ledger: another program's database is refused untouched.
  std::int64_t objects = 0;
  status = count_schema_objects(&objects);
  if (!status.ok()) return status;
  if (objects == 0) {
    if (options.read_only || !options.create_if_missing) {
      return Status::invalid_argument(path + ": not a proofline ledger (an empty database)");
    }
    status = create_schema_if_empty();
    if (!status.ok()) return status;
  }
  status = check_schema();
  if (!status.ok()) return status;
  if (!options.read_only) return exec("PRAGMA journal_mode=WAL", "cannot switch to WAL");
  return Status::success();
}

Status Connection::check_writable() const {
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

Status Connection::connect(bool immutable) {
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

Status Connection::count_schema_objects(std::int64_t* objects) {
  sqlite3_stmt* count = nullptr;
  int rc = sqlite3_prepare_v2(db_.get(), "SELECT count(*) FROM sqlite_master", -1, &count, nullptr);
  if (rc == SQLITE_OK && (rc = sqlite3_step(count)) == SQLITE_ROW) {
    *objects = sqlite3_column_int64(count, 0);
    rc = SQLITE_OK;
  }
  sqlite3_finalize(count);
  return rc == SQLITE_OK ? Status::success() : error("cannot read", rc);
}

Status Connection::create_schema_if_empty() {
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

Status Connection::check_schema() {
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
  if (version < Ledger::kOldestReadableSchemaVersion) {
    return Status::not_supported(
        path_ + ": ledger schema version " + std::to_string(version) + " predates version " +
        std::to_string(Ledger::kOldestReadableSchemaVersion) +
        ", whose schema enforces one registration per claim, versions in order and one "
        "decisive verdict per job; keep this file as a record (the older proofline still "
        "verifies it) and register the claims into a new ledger");
  }
  if (version > Ledger::kSchemaVersion) {
    return Status::not_supported(path_ + ": ledger schema version " + std::to_string(version) +
                                 " is newer than this build reads (" +
                                 std::to_string(Ledger::kSchemaVersion) +
                                 "); use a newer proofline");
  }
  schema_version_ = version;
  return Status::success();
}

Status Connection::error(const std::string& what, int rc) const {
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

Status Connection::exec(const char* sql, const std::string& what) {
  const int rc = sqlite3_exec(db_.get(), sql, nullptr, nullptr, nullptr);
  return rc == SQLITE_OK ? Status::success() : error(what, rc);
}

Status Connection::begin_immediate(const std::string& what) {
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

Status Connection::commit(const std::string& what) {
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

void Connection::rollback() {
  if (sqlite3_get_autocommit(db_.get()) == 0) {
    sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

// A lease is a lock, not a record: losing one to a power cut loses nothing (its
// holder is gone too), so its transactions skip the fsync that synchronous=FULL
// gives every entry. In WAL mode that keeps the file consistent; the next entry's
// commit syncs the lease rows along with it.
Status Connection::with_relaxed_durability(const std::function<Status()>& body) {
  Status status = exec("PRAGMA synchronous=NORMAL", "cannot configure");
  if (!status.ok()) return status;
  synchronous_full_ = false;
  status = body();
  const Status restored = restore_full_sync();
  return status.ok() ? restored : status;
}

Status Connection::restore_full_sync() {
  if (synchronous_full_) return Status::success();
  Status status = exec("PRAGMA synchronous=FULL", "cannot restore synchronous=FULL");
  if (status.ok()) synchronous_full_ = true;
  return status;
}

}  // namespace proofline::ledger::internal
