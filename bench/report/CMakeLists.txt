proofline_bench(report_bench SOURCES report_bench.cc LIBS proofline_report proofline_plot)
# The scale fixture of bench/report/scale_bench.sh: an N-claim ledger, one verdict each.
proofline_bench(scale_ledger SOURCES scale_ledger.cc
                LIBS proofline_claims proofline_ledger proofline_orchestrator CLI11::CLI11)
