proofline_bench(ledger_bench SOURCES ledger_bench.cc LIBS proofline_ledger SQLite::SQLite3)
