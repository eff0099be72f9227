#pragma once
// One SQLite connection to a ledger file, and its transactions: what the parts of
// the ledger share (the log, the stored tree, checkpoints, verification, the
// migration, job leases). Internal: callers use ledger.h.
//
// Contract: open() leaves a connection to a file that is a proofline ledger of a
// schema this build reads (or refuses with a Status naming the file and why;
// ledger.h, Status). Every write is one BEGIN IMMEDIATE ... COMMIT; an entry is
// committed with synchronous=FULL only. Not thread-safe, like the Ledger.

#include <sqlite3.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "src/ledger/ledger.h"
#include "src/ledger/sqlite_statement.h"

namespace proofline::ledger::internal {

/// "PROF": PRAGMA application_id of every ledger file.
inline constexpr std::int32_t kApplicationId = 0x50524F46;
inline constexpr char kMagic[] = "proofline-ledger";

class Connection {
 public:
  Connection(std::string path, const Options& options)
      : path_(std::move(path)), options_(options) {}
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Opens the file at path() as Options say: refuses a directory, a 0-byte file,
  /// a file that is not a ledger or of a schema this build does not read; creates
  /// a new ledger whole (a temporary file linked into place) when allowed; for a
  /// writer, WAL and synchronous=FULL. Writes nothing to a file that is not an
  /// empty database or a ledger.
  [[nodiscard]] Status open();

  sqlite3* db() const { return db_.get(); }
  const std::string& path() const { return path_; }
  const Options& options() const { return options_; }
  /// The file's schema_version: Ledger::kSchemaVersion, or 2, 3 or 4 for an older
  /// file opened read-only (a writer's is migrated, migration.h).
  int schema_version() const { return schema_version_; }
  void set_schema_version(int version) { schema_version_ = version; }

  /// "PATH: WHAT: sqlite's message" with the code ledger.h's Status documents for
  /// SQLite result `rc`: CORRUPT Corruption, NOTADB and TOOBIG InvalidArgument,
  /// CONSTRAINT Conflict, everything else (FULL, IOERR_*, READONLY, PERM, CANTOPEN,
  /// BUSY, NOMEM) IoError.
  [[nodiscard]] Status error(const std::string& what, int rc) const;
  [[nodiscard]] Status exec(const char* sql, const std::string& what);
  /// BEGIN IMMEDIATE, retried with backoff while another process holds the lock.
  [[nodiscard]] Status begin_immediate(const std::string& what);
  /// COMMIT, retried while busy; on failure the transaction is rolled back.
  [[nodiscard]] Status commit(const std::string& what);
  /// Rolls back the open transaction, if any.
  void rollback();
  /// Rolls the open transaction back when it leaves scope, so that every early return
  /// leaves the file as it was; after a COMMIT there is no transaction and it does nothing.
  struct RollbackOnExit {
    Connection* connection;
    ~RollbackOnExit() { connection->rollback(); }
  };

  /// Runs `body` (a transaction of rows outside the log: job leases) with
  /// synchronous=NORMAL, then restores FULL. A failure to restore it is returned,
  /// and every later append first restores it again (restore_full_sync), refusing
  /// to write while it cannot: an entry is never committed without its fsync.
  [[nodiscard]] Status with_relaxed_durability(const std::function<Status()>& body);
  [[nodiscard]] Status restore_full_sync();

 private:
  Status check_writable() const;
  Status connect(bool immutable);
  Status count_schema_objects(std::int64_t* objects);
  Status create_schema_if_empty();
  /// Reads the file's schema_version into schema_version_; refuses versions
  /// this build does not read.
  Status check_schema();

  std::string path_;
  Options options_;
  std::unique_ptr<sqlite3, DatabaseCloser> db_;
  int schema_version_ = 0;
  /// False while a lease transaction has lowered synchronous to NORMAL and it was
  /// not yet restored to FULL.
  bool synchronous_full_ = true;
};

}  // namespace proofline::ledger::internal
