proofline_bench(studies_bench SOURCES studies_bench.cc LIBS proofline_ffsm)
