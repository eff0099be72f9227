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
