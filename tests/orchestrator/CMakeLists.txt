if(NOT TARGET proofline_orchestrator)
  return()
endif()
foreach(suite process protocol judge runner run_loop)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}_test.cc)
    proofline_test(orchestrator_${suite}_test SOURCES ${suite}_test.cc LIBS proofline_orchestrator)
  endif()
endforeach()
if(TARGET proofline)
  # Hostile agent output and concurrent runs, with the real program and agents.
  proofline_test(orchestrator_hostile_run_test SOURCES hostile_run_test.cc
                 LIBS proofline_ledger proofline_common)
  add_dependencies(orchestrator_hostile_run_test proofline)
endif()
