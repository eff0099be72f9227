# The Slurm executor's tests. slurm_spool_test needs no cluster; slurm_executor_test
# needs a live one (scripts/slurm-local start) and skips, saying why, without it.
if(NOT TARGET proofline_orchestrator)
  return()
endif()
proofline_test(slurm_spool_test SOURCES spool_test.cc LIBS proofline_orchestrator)
proofline_test(slurm_queue_test SOURCES slurm_queue_test.cc LIBS proofline_orchestrator)

# Its own program, not through proofline_test: these tests share one cluster, and one
# of them marks its node DOWN, so ctest must never run two of them at once
# (RESOURCE_LOCK).
add_executable(slurm_executor_test slurm_executor_test.cc)
target_link_libraries(slurm_executor_test PRIVATE proofline_orchestrator)
proofline_test_options(slurm_executor_test)
proofline_test_suites(slurm_executor_test PROPERTIES RESOURCE_LOCK proofline_slurm_cluster)
# Batch jobs run their agents through the confining launcher.
add_dependencies(slurm_executor_test proofline-confine)
add_dependencies(slurm_spool_test proofline-confine)
