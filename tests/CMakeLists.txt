# The tests: one program per folder, tests/<folder>/ → bin/<folder>_tests, run by ctest
# one test suite per process.
#
# Why one program per folder: each test program links gtest, the libraries under test
# and their dependencies; 72 programs spent most of CI's 145 s of linking on that. A
# folder's files share one link (and one precompiled gtest + nlohmann-json header).
#
# Why one process per suite (not per TEST): a suite's SetUpTestSuite and its
# function-local caches (the planned claims, a prepared ledger) then run once, as
# they would for a user; the runner faults suite went from 13.9 s to 1.1 s. Suites
# still run in parallel (ctest -j), and every TEST's result is in
# <build>/junit/<folder>/<suite>.xml (scripts/test lists the skipped ones).

# proofline_test_paths: the source and binary folders, compiled into one file
# (tests/support/build_paths.h), so every other test source compiles to the same
# command in any clone and ccache serves it across clone paths.
add_library(proofline_test_paths STATIC support/build_paths.cc)
target_include_directories(proofline_test_paths PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(proofline_test_paths PRIVATE
  PROOFLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PROOFLINE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# proofline_test_pch: gtest, nlohmann-json and the standard headers every test uses,
# parsed once per tree and reused by every test program (REUSE_FROM needs the same
# flags, which all test code has). Named by <...> only, so the generated header names
# no path of this clone and ccache serves the precompiled header to any clone.
add_library(proofline_test_pch OBJECT support/precompiled.cc)
target_link_libraries(proofline_test_pch PUBLIC GTest::gtest nlohmann_json::nlohmann_json)
target_precompile_headers(proofline_test_pch PUBLIC <gtest/gtest.h> <nlohmann/json.hpp>
                          <filesystem> <string> <vector>)
# The flags of the test programs (proofline_test_options): -O1 in Release, and
# -pthread, which librsvg's usage requirements give some of them and a precompiled
# header must agree on (GCC and clang refuse it otherwise).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(proofline_test_pch PRIVATE -O1)
endif()
target_compile_options(proofline_test_pch PRIVATE -pthread)

# proofline_test_options(TARGET): what every test program gets. The test code itself
# needs no -O3 and compiles about a third faster at -O1; the libraries and programs
# under test keep the Release flags. Shared fixtures live in tests/support/.
function(proofline_test_options target)
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${target} PRIVATE -O1)
  endif()
  target_compile_options(${target} PRIVATE -pthread)
  target_link_libraries(${target} PRIVATE proofline_test_paths GTest::gtest GTest::gtest_main
                                          nlohmann_json::nlohmann_json)
  target_precompile_headers(${target} REUSE_FROM proofline_test_pch)
endfunction()

# proofline_test_suites(TARGET [PROPERTIES prop value...]): after TARGET is linked,
# lists its suites (--gtest_list_tests) and registers one ctest test per suite,
# named <folder>/<Suite>, with the given test properties (default TIMEOUT 600).
function(proofline_test_suites target)
  cmake_parse_arguments(ARG "" "" "PROPERTIES" ${ARGN})
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(ctest_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake)
  set(properties TIMEOUT 600 LABELS ${folder} ${ARG_PROPERTIES})
  string(REPLACE ";" "|" properties "${properties}")
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -D "program=$<TARGET_FILE:${target}>" -D "folder=${folder}"
            -D "ctest_file=${ctest_file}" -D "working_directory=${CMAKE_CURRENT_BINARY_DIR}"
            -D "junit_dir=${CMAKE_BINARY_DIR}/junit/${folder}" -D "properties=${properties}"
            -P ${PROJECT_SOURCE_DIR}/tests/support/gtest_suites.cmake
    BYPRODUCTS ${ctest_file}
    VERBATIM)
  # Until the program is built, ctest reports it as one failing test, not as nothing.
  set(include_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_include.cmake)
  file(WRITE ${include_file}
    "if(EXISTS [==[${ctest_file}]==])\n"
    "  include([==[${ctest_file}]==])\n"
    "else()\n"
    "  add_test([==[${folder}/${target}_NOT_BUILT]==] [==[${target}_NOT_BUILT]==])\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include_file})
endfunction()

# proofline_test(NAME SOURCES... LIBS libs...): adds the test files to their folder's
# program, <folder>_tests. NAME is an interface target carrying LIBS, so
# add_dependencies(NAME proofline) still makes the folder's program wait for the
# programs the test runs. A new test file is one more proofline_test(...) line (or one
# more source in an existing one) in its folder's CMakeLists.txt.
function(proofline_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(program ${folder}_tests)
  add_library(${name} INTERFACE)
  target_link_libraries(${name} INTERFACE ${ARG_LIBS})
  if(PROOFLINE_SANITIZE AND folder IN_LIST proofline_physics_test_dirs AND
     NOT name IN_LIST proofline_sanitized_physics_tests)
    return()  # the physics: tested in the Release tree only (below)
  endif()
  if(NOT TARGET ${program})
    add_executable(${program} ${ARG_SOURCES})
    proofline_test_options(${program})
    proofline_test_suites(${program})
  else()
    target_sources(${program} PRIVATE ${ARG_SOURCES})
  endif()
  target_link_libraries(${program} PRIVATE ${name})
endfunction()

# The sanitizer tree (PROOFLINE_SANITIZE) builds and runs the suites of the code with
# memory or concurrency risk: storage, parsing, sandboxing, spawning and judging
# agents, and the programs driven from outside (every folder but the two below). Of
# tests/ffsm and tests/agents it builds only proofline_sanitized_physics_tests, the
# MJCF loader's (it reads files a user hands in and copies MuJoCo's buffers; it is
# instrumented there, CMakeLists.txt); the rest test the Eigen/MuJoCo physics, which
# allocates nothing per call, is built uninstrumented in that tree
# (proofline_uninstrumented_dirs) and is covered by the Release run.
set(proofline_physics_test_dirs ffsm agents)
set(proofline_sanitized_physics_tests ffsm_mjcf_loader_test ffsm_mjcf_geometry_bounds_test)
foreach(dir common sandbox plot ledger rules claims orchestrator slurm report e2e demo hostile cli
            ffsm agents)
  add_subdirectory(${dir})
endforeach()
