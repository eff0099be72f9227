#include "src/ledger/sqlite_statement.h"

#include <cstring>

namespace proofline::ledger::internal {

int Statement::prepare(sqlite3* db, std::string_view sql) {
  sqlite3_finalize(stmt_);
  stmt_ = nullptr;
  return sqlite3_prepare_v3(db, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                            &stmt_, nullptr);
}

std::string_view Statement::column_text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  if (text == nullptr) return {};
  return {reinterpret_cast<const char*>(text),
          static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))};
}

bool Statement::column_hash(int column, Sha256Digest* hash) const {
  if (sqlite3_column_type(stmt_, column) != SQLITE_BLOB) return false;
  const void* blob = sqlite3_column_blob(stmt_, column);
  if (blob == nullptr || sqlite3_column_bytes(stmt_, column) != static_cast<int>(hash->size())) {
    return false;
  }
  std::memcpy(hash->data(), blob, hash->size());
  return true;
}

}  // namespace proofline::ledger::internal
