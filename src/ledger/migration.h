#pragma once
// Migrating a ledger file of an older schema in place (schema.sql, "Migration").
// Internal to the ledger: Ledger::open runs it for a writer.

//
// Contract: one IMMEDIATE transaction, all or nothing. A file another process
// migrated first is left as it is (success). A file whose schema text is not
// exactly the one its version was shipped with (schema_v2.sql, schema_v3.sql,
// schema_v4.sql), or whose rows the new constraints refuse, is refused as a Corruption naming
// what is wrong ("run proofline verify") and left untouched. The leaf bytes never
// change, so checkpoints, proofs and tiles stay valid.

#include "src/ledger/ledger.h"
#include "src/ledger/sqlite_connection.h"

namespace proofline::ledger::internal {

/// Rebuilds the entries table of a file of schema 2, 3 or 4 (connection's
/// schema_version) as schema.sql's, builds the claims map tables from its
/// entries and sets schema_version 5, as said above; on
/// success connection->schema_version() is Ledger::kSchemaVersion.
[[nodiscard]] Status migrate(Connection* connection);

/// Schema 3's slot of a decisive verdict as SQL over the columns of an entries row
/// (kind, payload): [claim_version,inputs_key,rerun_of] as json_extract writes it,
/// NULL for every other row but claim entries' versions (not computed here).
/// Schema 3's own rule, frozen with schema_v3.sql: it keys the rows of a version-2
/// file (its migration, and its reads as it is), never a new entry, whose key
/// its writer passes (src/claims/verdict_key.h computes the same text).
inline constexpr char kSchema3KeySql[] =
    "(CASE WHEN kind = 'verdict' AND json_extract(payload, '$.inputs_key') IS NOT NULL "
    "AND json_extract(payload, '$.verdict') <> 'ERROR' "
    "THEN json_extract(payload, '$.claim_version', '$.inputs_key', '$.rerun_of') END)";

}  // namespace proofline::ledger::internal
