proofline_bench(ledger_bench SOURCES ledger_bench.cc LIBS proofline_ledger proofline_claims SQLite::SQLite3)
