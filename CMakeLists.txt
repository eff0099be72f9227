cmake_minimum_required(VERSION 3.25)
project(proofline VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the benchmarks and the demo's time budget assume it.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PROOFLINE_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(PROOFLINE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PROOFLINE_BENCH "Build the Google Benchmark programs in bench/" ON)
option(PROOFLINE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

add_compile_options(-Wall -Wextra)
if(PROOFLINE_WERROR)
  add_compile_options(-Werror)
endif()
# The sanitizers instrument every folder but the Eigen/MuJoCo physics
# (proofline_uninstrumented_dirs, below): it allocates nothing per call and MuJoCo
# itself is an uninstrumented Debian library, so instrumenting it found nothing and
# cost about 8 minutes of CI. Every program links the sanitizer runtimes, so the
# instrumented code they call is still checked.
set(proofline_sanitize_options)
if(PROOFLINE_SANITIZE)
  set(proofline_sanitize_options -fsanitize=address,undefined -fno-omit-frame-pointer
                                 -fno-sanitize-recover=all)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's -Wmaybe-uninitialized misfires inside libstdc++ (std::regex,
    # std::function) once the sanitizers instrument it; the Release build keeps it.
    list(APPEND proofline_sanitize_options -Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(CLI11 REQUIRED)
find_package(mujoco REQUIRED)
# Debian's libmujoco-dev 2.2.2 exports /usr/include/libqhull_r/ as an include
# directory of mujoco::mujoco although MuJoCo's public headers never include qhull
# (that directory comes only with libqhull-dev). Drop include directories that do
# not exist so that linking mujoco::mujoco works without the unneeded package.
get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(mujoco_existing_includes)
foreach(dir IN LISTS mujoco_includes)
  if(EXISTS ${dir})
    list(APPEND mujoco_existing_includes ${dir})
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing_includes}")

find_package(Threads REQUIRED)
# librsvg + cairo draw the PNG copies of our SVG pictures (ffsm map --image FILE.png).
find_package(PkgConfig REQUIRED)
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0 cairo)
# jemalloc is the proofline program's allocator (src/cli/proofline/allocator.cc says
# why); a sanitizer build keeps the sanitizer's own allocator.
if(NOT PROOFLINE_SANITIZE)
  pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
endif()
find_package(GTest REQUIRED)
if(PROOFLINE_BENCH)
  find_package(benchmark REQUIRED)
endif()

# proofline_argv_code(TARGET | SOURCE FILE...): argv parsing code. CLI11 is header-only
# and instantiating it at -O3 costs twice the CPU of -O1 (command_registry.cc: 20 s
# against 11 s with g++ 12) for no runtime that matters, so such code is built at -O1
# in Release; the libraries it calls keep -O3.
function(proofline_argv_code)
  if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "TARGETS;SOURCES" ${ARGN})
  foreach(target IN LISTS ARG_TARGETS)
    target_compile_options(${target} PRIVATE -O1)
  endforeach()
  if(ARG_SOURCES)
    set_source_files_properties(${ARG_SOURCES} PROPERTIES COMPILE_OPTIONS -O1)
  endif()
endfunction()

# Where the shipped model and claims live; the programs embed the model too.
set(PROOFLINE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

enable_testing()

# Each concept is its own folder and library (README "Which library may use which").
# The physics folders are built without the sanitizers (see proofline_sanitize_options).
set(proofline_uninstrumented_dirs src/ffsm agents)
get_directory_property(proofline_compile_options COMPILE_OPTIONS)
foreach(dir src/common src/build_info src/sandbox src/models src/mjcf src/ffsm src/plot src/ledger src/rules src/claims
            src/orchestrator src/report agents src/cli tests bench fuzz)
  if(dir IN_LIST proofline_uninstrumented_dirs)
    set_directory_properties(PROPERTIES COMPILE_OPTIONS "${proofline_compile_options}")
  else()
    set_directory_properties(PROPERTIES COMPILE_OPTIONS
                             "${proofline_compile_options};${proofline_sanitize_options}")
  endif()
  if(dir STREQUAL "bench")
    # The benchmarks are not part of `all` (scripts/test neither builds nor runs them):
    # `scripts/build release benchmarks` builds them, and .ci/run does so to keep them
    # compiling.
    add_subdirectory(${dir} EXCLUDE_FROM_ALL)
  else()
    add_subdirectory(${dir})
  endif()
endforeach()

if(PROOFLINE_SANITIZE)
  # The MJCF loader reads files a user hands in and copies MuJoCo's error and name
  # buffers: instrumented like the rest of the input code (tests/CMakeLists.txt runs
  # its tests in the sanitizer tree).
  set_source_files_properties(src/ffsm/mjcf_loader.cc DIRECTORY src/ffsm
                              PROPERTIES COMPILE_OPTIONS "${proofline_sanitize_options}")
endif()

# `programs`: the two command-line programs and every agent (what scripts/demo needs),
# without the tests and benchmarks.
add_custom_target(programs)
add_dependencies(programs proofline ffsm)
get_property(agent_targets DIRECTORY agents PROPERTY BUILDSYSTEM_TARGETS)
foreach(target IN LISTS agent_targets)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    add_dependencies(programs ${target})
  endif()
endforeach()
