# Hostile agents as real processes against the real `proofline run`.
add_executable(hostile_memory_hog agents/memory_hog.cc)
proofline_test(hostile_agents_test SOURCES hostile_agents_test.cc
               LIBS proofline_ledger proofline_models proofline_common)
add_dependencies(hostile_agents_test proofline hostile_memory_hog)
proofline_test(run_stop_and_flags_test SOURCES run_stop_and_flags_test.cc
               LIBS proofline_ledger proofline_common)
add_dependencies(run_stop_and_flags_test proofline)
