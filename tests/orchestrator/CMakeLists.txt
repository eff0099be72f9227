foreach(suite process protocol judge runner run_loop)
  proofline_test(orchestrator_${suite}_test SOURCES ${suite}_test.cc LIBS proofline_orchestrator)
endforeach()
# Hostile agent output and concurrent runs, with the real program and agents.
proofline_test(orchestrator_hostile_run_test SOURCES hostile_run_test.cc
               LIBS proofline_ledger proofline_common)
add_dependencies(orchestrator_hostile_run_test proofline)
