file(GLOB orchestrator_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT orchestrator_sources)
  return()  # headers only so far
endif()
add_library(proofline_orchestrator STATIC ${orchestrator_sources})
target_include_directories(proofline_orchestrator PUBLIC ${PROJECT_SOURCE_DIR}/src
                                                         ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_orchestrator PUBLIC proofline_common proofline_sandbox proofline_rules
                                                    proofline_report_section
                                                    proofline_ledger Threads::Threads)
if(TARGET proofline_models)
  target_link_libraries(proofline_orchestrator PUBLIC proofline_models)
endif()

# Provenance names the commit the programs were built from (with "-dirty" when
# tracked files had uncommitted changes): project_commit.cmake regenerates
# project_commit.cc on every build, touching it only when the commit changes.
set(project_commit_source ${CMAKE_CURRENT_BINARY_DIR}/project_commit.cc)
add_custom_target(proofline_project_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${project_commit_source}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/project_commit.cmake
  BYPRODUCTS ${project_commit_source}
  COMMENT "Stamping the project commit"
  VERBATIM)
target_sources(proofline_orchestrator PRIVATE ${project_commit_source})
add_dependencies(proofline_orchestrator proofline_project_commit)
