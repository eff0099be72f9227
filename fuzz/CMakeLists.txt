# libFuzzer targets: every fuzz/*_fuzzer.cc becomes a program of the same name,
# built with -fsanitize=fuzzer,address,undefined and linked to every proofline_*
# library. Built only with -DPROOFLINE_FUZZ=ON and clang (scripts/build fuzz);
# scripts/fuzz runs each one for a bounded time over tests/fuzz_corpus/<name>/.
if(NOT PROOFLINE_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "PROOFLINE_FUZZ needs clang (the compiler is ${CMAKE_CXX_COMPILER_ID}); "
                  "fuzz/ is skipped. Use scripts/build fuzz.")
  return()
endif()

set(PROOFLINE_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
                              -fno-omit-frame-pointer)

# Every library target named proofline_* in the tree. fuzz/ is added last, so
# they all exist by now.
function(proofline_collect_libraries dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  set(found ${${out}})
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(target MATCHES "^proofline_" AND type MATCHES "^(STATIC|SHARED|OBJECT|INTERFACE)_LIBRARY$")
      list(APPEND found ${target})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(subdir IN LISTS subdirs)
    proofline_collect_libraries(${subdir} found)
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
set(proofline_libraries)
proofline_collect_libraries(${PROJECT_SOURCE_DIR} proofline_libraries)
message(STATUS "Fuzzers link: ${proofline_libraries}")

# The libraries get coverage instrumentation (fuzzer-no-link) and the sanitizers,
# or the fuzzer would be blind to the code it tests; whoever links them gets the
# sanitizer runtimes.
foreach(library IN LISTS proofline_libraries)
  get_target_property(type ${library} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link ${PROOFLINE_FUZZ_SANITIZERS})
  endif()
  target_link_options(${library} INTERFACE -fsanitize=address,undefined)
endforeach()

file(GLOB fuzzer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cc)
foreach(source IN LISTS fuzzer_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${PROOFLINE_FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${proofline_libraries})
  target_compile_definitions(${name} PRIVATE PROOFLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
