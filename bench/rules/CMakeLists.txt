proofline_bench(rules_bench SOURCES rules_bench.cc LIBS proofline_rules)
