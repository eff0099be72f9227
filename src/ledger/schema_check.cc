// Verify's schema check: the file's schema must be the one schema.sql creates,
// object for object and text for text. Names alone prove nothing: a trigger
// rewritten through PRAGMA writable_schema keeps its name and loses its body.
#include "src/ledger/schema_check.h"

#include <map>
#include <utility>

#include "ledger_schema_sql.h"

namespace proofline::ledger::internal {
namespace {

// (type, name) -> sql text (empty for SQLite's own automatic indexes).
using SchemaObjects = std::map<std::pair<std::string, std::string>, std::string>;

int read_schema_objects(sqlite3* db, SchemaObjects* objects) {
  sqlite3_stmt* query = nullptr;
  int rc = sqlite3_prepare_v2(db, "SELECT type, name, sql FROM sqlite_master", -1, &query, nullptr);
  if (rc != SQLITE_OK) return rc;
  while ((rc = sqlite3_step(query)) == SQLITE_ROW) {
    auto text = [query](int column) {
      const unsigned char* value = sqlite3_column_text(query, column);
      return value == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(value));
    };
    (*objects)[{text(0), text(1)}] = text(2);
  }
  sqlite3_finalize(query);
  return rc == SQLITE_DONE ? SQLITE_OK : rc;
}

}  // namespace

const char* schema_sql_of(int schema_version) {
  switch (schema_version) {
    case 2:
      return kSchemaV2Sql;
    case 3:
      return kSchemaV3Sql;
    case 4:
      return kSchemaV4Sql;
    default:
      return kSchemaSql;
  }
}

Status check_schema_text(Connection& connection, const char* schema_sql) {
  const std::string& path = connection.path();
  sqlite3* raw = nullptr;
  int rc = sqlite3_open_v2(":memory:", &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_MEMORY, nullptr);
  std::unique_ptr<sqlite3, DatabaseCloser> reference(raw);
  if (rc == SQLITE_OK) rc = sqlite3_exec(reference.get(), schema_sql, nullptr, nullptr, nullptr);
  SchemaObjects expected;
  if (rc == SQLITE_OK) rc = read_schema_objects(reference.get(), &expected);
  if (rc != SQLITE_OK) {
    return Status::io_error(
        path + ": cannot build the reference schema: " + sqlite3_errmsg(reference.get()));
  }
  SchemaObjects found;
  rc = read_schema_objects(connection.db(), &found);
  if (rc != SQLITE_OK) return connection.error("cannot read the schema", rc);

  for (const auto& [key, sql] : expected) {
    const auto& [type, name] = key;
    const auto it = found.find(key);
    if (it == found.end()) {
      return Status::corruption(path + ": the " + type + " " + name +
                                " is missing: the schema was altered (its integrity "
                                "constraints no longer hold)");
    }
    if (it->second != sql) {
      return Status::corruption(path + ": the " + type + " " + name +
                                " differs from the one proofline creates: the schema was altered");
    }
  }
  for (const auto& [key, sql] : found) {
    if (expected.count(key) == 0) {
      return Status::corruption(path + ": an unexpected " + key.first + " " + key.second +
                                " is in the schema: the schema was altered");
    }
  }
  return Status::success();
}

}  // namespace proofline::ledger::internal
