add_library(proofline_cli_support STATIC command_registry.cc help_export.cc)
target_include_directories(proofline_cli_support PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(proofline_cli_support PUBLIC CLI11::CLI11 proofline_common)
# --version prints the project version.
target_compile_definitions(proofline_cli_support PRIVATE PROOFLINE_VERSION="${PROJECT_VERSION}")

# Command files register themselves (command_registry.h); they are linked as object
# files into the program, never through a static library that could drop them.
file(GLOB ffsm_command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ffsm/*.cc)
add_executable(ffsm ${ffsm_command_sources})
target_link_libraries(ffsm PRIVATE proofline_cli_support PkgConfig::RSVG)
if(TARGET proofline_ffsm)
  target_link_libraries(ffsm PRIVATE proofline_ffsm)
endif()
# The build-stamped commit (common/build_info.h) for --version.
target_link_libraries(ffsm PRIVATE proofline_build_info)

file(GLOB proofline_command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/proofline/*.cc)
add_executable(proofline ${proofline_command_sources})
target_link_libraries(proofline PRIVATE proofline_cli_support)
foreach(lib proofline_ledger proofline_rules proofline_claims proofline_orchestrator proofline_report
            proofline_build_info)
  if(TARGET ${lib})
    target_link_libraries(proofline PRIVATE ${lib})
  endif()
endforeach()
# `proofline demo` registers the shipped claims from the source tree by default.
target_compile_definitions(proofline PRIVATE PROOFLINE_CLAIMS_DIR="${PROJECT_SOURCE_DIR}/claims")
if(TARGET proofline_plot)
  target_link_libraries(proofline PRIVATE proofline_plot)
  target_link_libraries(ffsm PRIVATE proofline_plot)
endif()
if(TARGET proofline_models)
  target_link_libraries(proofline PRIVATE proofline_models)
endif()
proofline_argv_code(TARGETS proofline_cli_support ffsm proofline)
