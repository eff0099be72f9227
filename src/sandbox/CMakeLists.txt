add_library(proofline_sandbox STATIC
  environment.cc
  job_view.cc
  landlock_rules.cc
  spawn.cc
  support.cc
  view.cc
)
target_include_directories(proofline_sandbox PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_sandbox PUBLIC nlohmann_json::nlohmann_json)

# The confining launcher of batch jobs (the Slurm executor's batch script runs it on
# the compute node): the same confinement as a local run, one agent or one array
# task's batch of agents per process.
add_executable(proofline-confine launcher_main.cc launcher.cc batch_task.cc)
target_link_libraries(proofline-confine PRIVATE proofline_sandbox proofline_common CLI11::CLI11)
