add_library(proofline_cli_support STATIC command_registry.cc help_export.cc)
target_include_directories(proofline_cli_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_cli_support PUBLIC CLI11::CLI11 proofline_common)
# --version prints the project version.
target_compile_definitions(proofline_cli_support PRIVATE PROOFLINE_VERSION="${PROJECT_VERSION}")

# Command files register themselves (command_registry.h); they are linked as object
# files into the program, never through a static library that could drop them.
add_executable(ffsm
  ffsm/cmd_conditioning.cc
  ffsm/cmd_factorize.cc
  ffsm/cmd_ik.cc
  ffsm/cmd_map.cc
  ffsm/cmd_sweep.cc
  ffsm/ffsm_args.cc
  ffsm/main.cc
  ffsm/map_image.cc
  ffsm/study_cli.cc
  ffsm/svg_to_png.cc
)
# proofline_build_info: the build-stamped commit (src/build_info/build_info.h) for --version.
target_link_libraries(ffsm PRIVATE proofline_cli_support proofline_ffsm proofline_plot
                                   proofline_build_info PkgConfig::RSVG)

add_executable(proofline
  proofline/cmd_amend.cc
  proofline/cmd_checkpoint.cc
  proofline/cmd_demo.cc
  proofline/cmd_diff.cc
  proofline/cmd_export.cc
  proofline/cmd_head.cc
  proofline/cmd_keygen.cc
  proofline/cmd_log.cc
  proofline/cmd_prove.cc
  proofline/cmd_register.cc
  proofline/cmd_report.cc
  proofline/cmd_run.cc
  proofline/cmd_show.cc
  proofline/cmd_status.cc
  proofline/cmd_verify.cc
  proofline/cmd_witness.cc
  proofline/ledger_access.cc
  proofline/ledger_location.cc
  proofline/main.cc
  proofline/run_flags.cc
)
target_link_libraries(proofline PRIVATE proofline_cli_support proofline_ledger proofline_rules
                                        proofline_claims proofline_orchestrator proofline_report
                                        proofline_build_info proofline_plot proofline_models
                                        proofline_model_check)
if(NOT PROOFLINE_SANITIZE)
  target_sources(proofline PRIVATE proofline/allocator.cc)
  target_link_libraries(proofline PRIVATE PkgConfig::JEMALLOC)
endif()
# `proofline demo` registers the shipped claims from the source tree by default.
# The demo's default claims folder is this source tree's: the only absolute path in
# a compile command of the programs, kept to the one file that needs it.
set_source_files_properties(proofline/cmd_demo.cc PROPERTIES
  COMPILE_DEFINITIONS PROOFLINE_CLAIMS_DIR="${PROJECT_SOURCE_DIR}/claims")
proofline_argv_code(TARGETS proofline_cli_support ffsm proofline)
add_dependencies(proofline proofline-confine)  # runs Slurm batch jobs confined
