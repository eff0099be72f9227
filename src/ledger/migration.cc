// Schema 2, 3 or 4 -> 5 in place (migration.h, schema.sql "Migration"): the
// entries table is rebuilt with schema.sql's text in one IMMEDIATE transaction,
// every row inserted again in seq order, so that the CHECK, the unique index and
// the version trigger of schema 5 judge each one, and the claims map tables are
// built from the rows; a file they refuse is left as it was. Nothing hashed
// changes: the leaf bytes of every entry before 5 are {claim_id, kind,
// payload_sha256, seq, time}.
#include "src/ledger/migration.h"

#include <string>
#include <utility>
#include <vector>

#include "ledger_schema_sql.h"
#include "src/ledger/claims_map_store.h"
#include "src/ledger/schema_check.h"

namespace proofline::ledger::internal {
namespace {

// The slot of each row of the old table (entries_old), as schema 5 stores it.
// Schema 4: its slots as they are. Schema 3: its slots but -1 - seq (a verdict unique under
// nothing), which becomes NULL; its CHECK held every text slot to the payload, so they are the keys
// the writer computes for the same payloads. Schema 2: a claim entry's version, and schema 3's key
// of a decisive verdict (kSchema3KeySql).
std::string copy_entries(int from_version) {
  const std::string slot =
      from_version == 4 ? "slot"
      : from_version == 3
          ? "CASE WHEN typeof(slot) = 'integer' AND slot < 0 THEN NULL ELSE slot END"
          : std::string(
                "CASE WHEN kind IN ('claim_registered', 'claim_amended') THEN "
                "json_extract(payload, '$.version') ELSE ") +
                kSchema3KeySql + " END";
  return "INSERT INTO entries (seq, kind, claim_id, time, payload, leaf_hash, slot) "
         "SELECT seq, kind, claim_id, time, payload, leaf_hash, " +
         slot + " FROM entries_old ORDER BY seq";
}

// Runs `sql` on `db` and collects the first column of each row.
int texts_of(sqlite3* db, const char* sql, std::vector<std::string>* texts) {
  sqlite3_stmt* query = nullptr;
  int rc = sqlite3_prepare_v2(db, sql, -1, &query, nullptr);
  if (rc != SQLITE_OK) return rc;
  while ((rc = sqlite3_step(query)) == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(query, 0);
    texts->emplace_back(text == nullptr ? "" : reinterpret_cast<const char*>(text));
  }
  sqlite3_finalize(query);
  return rc == SQLITE_DONE ? SQLITE_OK : rc;
}

// The statements that create schema.sql's entries table and its indexes and
// triggers, and the claims map tables, in an order that can run: read from
// schema.sql applied to an empty database, so that the migrated file's objects
// have exactly the text verify expects.
int current_entries_objects(std::vector<std::string>* statements) {
  sqlite3* raw = nullptr;
  int rc = sqlite3_open_v2(":memory:", &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_MEMORY, nullptr);
  std::unique_ptr<sqlite3, DatabaseCloser> reference(raw);
  if (rc == SQLITE_OK) rc = sqlite3_exec(reference.get(), kSchemaSql, nullptr, nullptr, nullptr);
  if (rc == SQLITE_OK) {
    rc = texts_of(reference.get(),
                  "SELECT sql FROM sqlite_master WHERE tbl_name IN ('entries', "
                  "'claims_map_records', 'claims_map_nodes') AND sql IS NOT NULL "
                  "ORDER BY CASE type WHEN 'table' THEN 0 WHEN 'index' THEN 1 ELSE 2 END, name",
                  statements);
  }
  return rc;
}

}  // namespace

Status migrate(Connection* connection) {
  const std::string& path = connection->path();
  const int kSchemaVersion = Ledger::kSchemaVersion;
  const int from = connection->schema_version();
  const std::string what = "cannot migrate the ledger from schema version " + std::to_string(from) +
                           " to " + std::to_string(kSchemaVersion);
  if (from != 2 && from != 3 && from != 4) {
    return Status::not_supported(path + ": " + what + ": no migration from that version");
  }
  Status status = connection->begin_immediate(what);
  if (!status.ok()) return status;
  const Connection::RollbackOnExit end{connection};
  // Another writer may have migrated the file since check_schema read it.
  std::vector<std::string> version;
  int rc =
      texts_of(connection->db(), "SELECT value FROM meta WHERE key = 'schema_version'", &version);
  if (rc != SQLITE_OK) return connection->error(what, rc);
  if (version.size() == 1 && version[0] == std::to_string(kSchemaVersion)) {
    connection->set_schema_version(kSchemaVersion);
    return connection->commit(what);
  }
  if (version.size() != 1 || version[0] != std::to_string(from)) {
    return Status::corruption(path + ": " + what + ": its schema_version changed while opening");
  }
  // A file whose constraints were altered is not rebuilt into a clean one: verify
  // names what was altered.
  status = check_schema_text(*connection, schema_sql_of(from));
  if (!status.ok()) {
    std::string why = status.message();
    if (why.rfind(path + ": ", 0) == 0) why.erase(0, path.size() + 2);
    return Status::corruption(path + ": " + what + ": " + why + " (run proofline verify)");
  }
  std::vector<std::string> old_objects;
  rc = texts_of(connection->db(),
                "SELECT 'DROP ' || type || ' ' || name FROM sqlite_master WHERE tbl_name = "
                "'entries' AND type IN ('index', 'trigger') AND sql IS NOT NULL",
                &old_objects);
  std::vector<std::string> new_objects;
  if (rc == SQLITE_OK) rc = current_entries_objects(&new_objects);
  if (rc != SQLITE_OK) return connection->error(what, rc);

  std::vector<std::string> steps = std::move(old_objects);
  steps.emplace_back("ALTER TABLE entries RENAME TO entries_old");
  steps.insert(steps.end(), new_objects.begin(), new_objects.end());
  steps.emplace_back(copy_entries(from));
  steps.emplace_back("DROP TABLE entries_old");
  for (const std::string& step : steps) {
    rc = sqlite3_exec(connection->db(), step.c_str(), nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK) {
      Status failed = connection->error(what, rc);
      // An entry the constraints refuse is the file's fault, not the disk's.
      if ((rc & 0xff) == SQLITE_CONSTRAINT) {
        return Status::corruption(failed.message() + ": an entry breaks the integrity constraints");
      }
      return failed;
    }
  }
  // The claims map of every entry, from the stored leaf hashes (no leaf before
  // schema 5 carries a root, so each is its base leaf hash). Not trusted by itself:
  // the first signed append rebuilds it from the checked entries and compares.
  claims_map::Builder built;
  {
    Statement rows;
    if (rows.prepare(connection->db(),
                     "SELECT claim_id, kind, leaf_hash FROM entries ORDER BY seq") != SQLITE_OK) {
      return connection->error(what, sqlite3_errcode(connection->db()));
    }
    while ((rc = rows.step()) == SQLITE_ROW) {
      Hash leaf{};
      const std::optional<EntryKind> kind = parse_entry_kind(std::string(rows.column_text(1)));
      if (!kind || !rows.column_hash(2, &leaf)) {
        return Status::corruption(path + ": " + what +
                                  ": an entry has an unknown kind or a malformed leaf hash (run "
                                  "proofline verify)");
      }
      built.add(std::string(rows.column_text(0)), *kind, leaf);
    }
    if (rc != SQLITE_DONE) return connection->error(what, rc);
  }
  built.finish();
  ClaimsMapStore store(connection);
  status = store.prepare();
  if (status.ok()) status = store.write_all(built);
  if (!status.ok()) return status;
  rc = sqlite3_exec(connection->db(),
                    ("UPDATE meta SET value = '" + std::to_string(kSchemaVersion) +
                     "' WHERE key = 'schema_version'")
                        .c_str(),
                    nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) return connection->error(what, rc);
  status = connection->commit(what);
  if (status.ok()) connection->set_schema_version(kSchemaVersion);
  return status;
}

}  // namespace proofline::ledger::internal
