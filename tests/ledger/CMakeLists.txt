set(ledger_test_libs proofline_ledger SQLite::SQLite3)
proofline_test(ledger_merkle_test SOURCES merkle_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_test SOURCES ledger_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_corruption_test SOURCES corruption_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_recovery_test SOURCES recovery_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_fault_injection_test SOURCES fault_injection_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_concurrency_test SOURCES concurrency_test.cc LIBS ${ledger_test_libs})
# Runs the proofline program itself.
proofline_test(ledger_cli_test SOURCES cli_test.cc LIBS ${ledger_test_libs})
add_dependencies(ledger_cli_test proofline)
proofline_test(ledger_integrity_constraints_test SOURCES integrity_constraints_test.cc
               LIBS ${ledger_test_libs})
# Signed checkpoints, proofs, tiles and the witness.
proofline_test(ledger_note_test SOURCES note_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_proofs_test SOURCES proofs_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_signed_test SOURCES signed_ledger_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_tiles_test SOURCES tiles_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_witness_test SOURCES witness_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_tlog_cli_test SOURCES tlog_cli_test.cc LIBS ${ledger_test_libs})
add_dependencies(ledger_tlog_cli_test proofline)
# The end of a job in one transaction, and the lease's indexed lookup.
proofline_test(ledger_job_end_test SOURCES job_end_test.cc LIBS ${ledger_test_libs})
# Schema 2 files, built from the shipped src/ledger/schema_v2.sql, read and migrated.
proofline_test(ledger_migration_test SOURCES migration_test.cc LIBS ${ledger_test_libs})
# Issue 21's attacks on signing, run with the proofline program: forgeries by a
# co-researcher without the key, rollbacks, the witness's race, keys, small files.
proofline_test(ledger_laundering_test SOURCES laundering_test.cc LIBS ${ledger_test_libs})
add_dependencies(ledger_laundering_test proofline)
# Readers check what they read against the signed root (issue 21 §2): forgeries
# without the key that no append follows, run with the proofline program.
proofline_test(ledger_reader_forgery_test SOURCES reader_forgery_test.cc LIBS ${ledger_test_libs})
add_dependencies(ledger_reader_forgery_test proofline)
# The claims map: one-claim reads see all of a claim's entries (entries relabelled,
# map tables edited, forged absence), run with the proofline program; the map
# against one recomputed with OpenSSL.
proofline_test(ledger_claims_map_test SOURCES claims_map_test.cc LIBS ${ledger_test_libs})
add_dependencies(ledger_claims_map_test proofline)
# Schema 4 -> 5 on a file written by the schema-4 build (tests/ledger/data/schema4).
proofline_test(ledger_schema4_fixture_test SOURCES schema4_fixture_test.cc LIBS ${ledger_test_libs})
add_dependencies(ledger_schema4_fixture_test proofline)
# Schema 3 -> 4 on a file written by the schema-3 build (tests/ledger/data/schema3),
# with the claims library's keys, run with the proofline program.
proofline_test(ledger_schema3_fixture_test SOURCES schema3_fixture_test.cc
               LIBS ${ledger_test_libs} proofline_claims)
add_dependencies(ledger_schema3_fixture_test proofline)
