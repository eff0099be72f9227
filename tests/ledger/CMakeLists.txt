set(ledger_test_libs proofline_ledger SQLite::SQLite3)
proofline_test(ledger_merkle_test SOURCES merkle_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_test SOURCES ledger_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_corruption_test SOURCES corruption_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_recovery_test SOURCES recovery_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_fault_injection_test SOURCES fault_injection_test.cc LIBS ${ledger_test_libs})
proofline_test(ledger_concurrency_test SOURCES concurrency_test.cc LIBS ${ledger_test_libs})
# Runs the proofline program itself.
proofline_test(ledger_cli_test SOURCES cli_test.cc LIBS ${ledger_test_libs})
if(TARGET proofline)
  add_dependencies(ledger_cli_test proofline)
endif()
proofline_test(ledger_integrity_constraints_test SOURCES integrity_constraints_test.cc
               LIBS ${ledger_test_libs})
