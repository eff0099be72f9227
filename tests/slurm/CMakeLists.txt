# The Slurm executor's tests. slurm_spool_test needs no cluster; slurm_executor_test
# needs a live one (scripts/slurm-local start) and skips, saying why, without it.
if(NOT TARGET proofline_orchestrator)
  return()
endif()
proofline_test(slurm_spool_test SOURCES spool_test.cc LIBS proofline_orchestrator)
proofline_test(slurm_executor_test SOURCES slurm_executor_test.cc LIBS proofline_orchestrator)
