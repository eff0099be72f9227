# End-to-end tests drive the built programs from the outside.
proofline_test(e2e_run_test SOURCES run_e2e_test.cc LIBS proofline_orchestrator)
add_dependencies(e2e_run_test proofline)
