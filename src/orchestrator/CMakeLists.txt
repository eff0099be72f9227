file(GLOB orchestrator_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT orchestrator_sources)
  return()  # headers only so far
endif()
add_library(proofline_orchestrator STATIC ${orchestrator_sources})
target_include_directories(proofline_orchestrator PUBLIC ${PROJECT_SOURCE_DIR}/src
                                                         ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_orchestrator PUBLIC proofline_common proofline_rules
                                                    proofline_ledger Threads::Threads)
if(TARGET proofline_models)
  target_link_libraries(proofline_orchestrator PUBLIC proofline_models)
endif()

# Provenance names the commit the programs were configured from (with "-dirty"
# when the work tree had uncommitted changes then); reconfigure to refresh it.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse HEAD
                OUTPUT_VARIABLE proofline_commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT proofline_commit)
  set(proofline_commit unknown)
else()
  execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE proofline_dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(proofline_dirty)
    string(APPEND proofline_commit "-dirty")
  endif()
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/runner.cc PROPERTIES
  COMPILE_DEFINITIONS PROOFLINE_PROJECT_COMMIT="${proofline_commit}")
