#pragma once
// Thin owners of SQLite handles for the ledger's implementation. Not part of
// the ledger's interface: callers use ledger.h.

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "src/common/sha256.h"

namespace proofline::ledger::internal {

struct DatabaseCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};

/// A prepared statement, finalized on destruction. step() leaves the statement
/// reset only when it returns something other than SQLITE_ROW; a StatementReset
/// guard resets it on every path, so no read transaction outlives its use.
class Statement {
 public:
  Statement() = default;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(stmt_); }

  /// Prepares `sql` on `db` as a persistent statement; returns the SQLite code.
  int prepare(sqlite3* db, std::string_view sql);

  // Bound text and blobs are not copied: they must outlive the step() that uses them.
  void bind_int64(int index, std::int64_t value) { sqlite3_bind_int64(stmt_, index, value); }
  void bind_null(int index) { sqlite3_bind_null(stmt_, index); }
  void bind_text(int index, std::string_view text) {
    sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_STATIC);
  }
  void bind_hash(int index, const Sha256Digest& hash) {
    sqlite3_bind_blob(stmt_, index, hash.data(), static_cast<int>(hash.size()), SQLITE_STATIC);
  }

  int step() { return sqlite3_step(stmt_); }
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  std::int64_t column_int64(int column) const { return sqlite3_column_int64(stmt_, column); }
  /// SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB or SQLITE_NULL.
  int column_type(int column) const { return sqlite3_column_type(stmt_, column); }
  /// The column as text (SQLite converts other types); empty for NULL.
  std::string_view column_text(int column) const;
  /// The column as bytes; false unless it is a BLOB of exactly 32 bytes.
  bool column_hash(int column, Sha256Digest* hash) const;
  int column_bytes(int column) const { return sqlite3_column_bytes(stmt_, column); }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

/// Resets a statement when the scope that stepped it ends.
class StatementReset {
 public:
  explicit StatementReset(Statement* statement) : statement_(statement) {}
  StatementReset(const StatementReset&) = delete;
  StatementReset& operator=(const StatementReset&) = delete;
  ~StatementReset() { statement_->reset(); }

 private:
  Statement* statement_;
};

/// Runs the reads of its scope as one snapshot: BEGIN unless a transaction is
/// already open, ROLLBACK at the end of the scope (declare it before the
/// StatementReset guards of the statements it covers).
class ReadSnapshot {
 public:
  explicit ReadSnapshot(sqlite3* db) : db_(db) {
    if (sqlite3_get_autocommit(db_) != 0) {
      began_ = sqlite3_exec(db_, "BEGIN", nullptr, nullptr, nullptr) == SQLITE_OK;
    }
  }
  ReadSnapshot(const ReadSnapshot&) = delete;
  ReadSnapshot& operator=(const ReadSnapshot&) = delete;
  ~ReadSnapshot() {
    if (began_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }

 private:
  sqlite3* db_;
  bool began_ = false;
};

}  // namespace proofline::ledger::internal
