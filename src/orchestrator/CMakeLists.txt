# The executors: processes, the local runner, the Slurm executor and its spool, and
# the judging and recording of each finished job. The vocabulary they share with the
# report (claims, plans, verdict records) is src/claims.
add_library(proofline_orchestrator STATIC
  judge.cc
  local_executor.cc
  process.cc
  progress_line.cc
  protocol.cc
  resolution.cc
  run_loop.cc
  run_plan.cc
  runner.cc
  slurm_executor.cc
  slurm_queue.cc
  spool.cc
  stop_signals.cc
  verdict_recording.cc
)
target_include_directories(proofline_orchestrator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_orchestrator PUBLIC proofline_claims proofline_common
                                                    proofline_build_info proofline_sandbox
                                                    proofline_rules proofline_ledger
                                                    proofline_models Threads::Threads)
