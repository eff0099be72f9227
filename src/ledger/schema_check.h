#pragma once
// Verify's check of the schema itself: the file's schema must be the one its
// version was shipped with (schema.sql, schema_v3.sql, schema_v2.sql), object for
// object and text for text. Names alone prove nothing: a trigger rewritten
// through PRAGMA writable_schema keeps its name and loses its body. Internal.

#include "src/ledger/ledger.h"
#include "src/ledger/sqlite_connection.h"

namespace proofline::ledger::internal {

/// The schema text files of `schema_version` are held to.
const char* schema_sql_of(int schema_version);

/// Every table, index and trigger in the file's sqlite_master has exactly the SQL
/// text `schema_sql` creates, and no other object exists; else a Corruption naming
/// the object, so that a constraint neutered through writable_schema is found.
[[nodiscard]] Status check_schema_text(Connection& connection, const char* schema_sql);

}  // namespace proofline::ledger::internal
