include(GoogleTest)

# proofline_test_paths: the source and binary folders, compiled into one file
# (tests/support/build_paths.h), so every other test source compiles to the same
# command in any clone and ccache serves it across clone paths.
add_library(proofline_test_paths STATIC support/build_paths.cc)
target_include_directories(proofline_test_paths PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(proofline_test_paths PRIVATE
  PROOFLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PROOFLINE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# proofline_test(NAME SOURCES... LIBS libs...): one executable per test file, so a
# suite that does not build never hides another. Tests run from the build tree and
# find the shipped files through tests/support/build_paths.h.
function(proofline_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  # Shared fixtures live in tests/support/ ("tests/support/scratch_directory.h").
  # The test code itself needs no -O3, and compiles about a third faster at -O1;
  # the libraries and programs under test keep the Release flags.
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${name} PRIVATE -O1)
  endif()
  target_link_libraries(${name} PRIVATE proofline_test_paths)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(dir common sandbox ffsm plot ledger rules claims orchestrator slurm agents report e2e demo hostile cli)
  add_subdirectory(${dir})
endforeach()
