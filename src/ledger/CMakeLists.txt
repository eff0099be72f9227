# The schema is shipped as schema.sql and compiled into the library, so the file
# a reviewer reads is the one the program runs; schema_v2.sql, v3 and v4 are
# the schemas of older files, which verify still reads and a writer migrates.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/schema.sql ${CMAKE_CURRENT_SOURCE_DIR}/schema_v2.sql
  ${CMAKE_CURRENT_SOURCE_DIR}/schema_v3.sql ${CMAKE_CURRENT_SOURCE_DIR}/schema_v4.sql)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schema.sql LEDGER_SCHEMA_SQL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schema_v2.sql LEDGER_SCHEMA_V2_SQL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schema_v3.sql LEDGER_SCHEMA_V3_SQL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schema_v4.sql LEDGER_SCHEMA_V4_SQL)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/ledger_schema_sql.h
  CONTENT "#pragma once\n// Generated from src/ledger/schema.sql, schema_v2.sql, schema_v3.sql and schema_v4.sql by src/ledger/CMakeLists.txt.\nnamespace proofline::ledger::internal {\ninline constexpr char kSchemaSql[] = R\"schema_sql(@LEDGER_SCHEMA_SQL@)schema_sql\";\ninline constexpr char kSchemaV2Sql[] = R\"schema_sql(@LEDGER_SCHEMA_V2_SQL@)schema_sql\";\ninline constexpr char kSchemaV3Sql[] = R\"schema_sql(@LEDGER_SCHEMA_V3_SQL@)schema_sql\";\ninline constexpr char kSchemaV4Sql[] = R\"schema_sql(@LEDGER_SCHEMA_V4_SQL@)schema_sql\";\n}\n"
  @ONLY)

add_library(proofline_ledger
  checkpoint.cc
  claims_map.cc
  claims_map_store.cc
  entry.cc
  ledger_verify.cc
  migration.cc
  job_leases.cc
  merkle.cc
  schema_check.cc
  note.cc
  signer_state.cc
  signing.cc
  slot.cc
  status_error.cc
  small_file.cc
  sqlite_checkpoints.cc
  sqlite_claims_map.cc
  sqlite_connection.cc
  sqlite_ledger.cc
  sqlite_read_checks.cc
  sqlite_tree.cc
  sqlite_statement.cc
  subtrees.cc
  tiles.cc
  witness.cc
)
target_include_directories(proofline_ledger
  PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(proofline_ledger PUBLIC SQLite::SQLite3 proofline_common)
