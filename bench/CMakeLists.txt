if(NOT PROOFLINE_BENCH)
  return()
endif()

# proofline_bench(NAME SOURCES... LIBS libs...): Google Benchmark programs. Run them
# from a Release build; each compares our code with its baseline in the same binary.
# They are outside `all`: `scripts/build release benchmarks` builds every one.
add_custom_target(benchmarks)
function(proofline_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE PROOFLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PROOFLINE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(benchmarks ${name})
endfunction()

foreach(dir ffsm studies ledger rules orchestrator report)
  add_subdirectory(${dir})
endforeach()
