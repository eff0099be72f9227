# libFuzzer targets: every fuzz/*_fuzzer.cc becomes a program of the same name,
# built with -fsanitize=fuzzer,address,undefined and linked to the libraries of the
# fuzzed code. Built with -DPROOFLINE_FUZZ=ON and clang, in the sanitizer tree
# (scripts/build sanitize or fuzz: build-asan/); scripts/fuzz runs each one for a
# bounded time over tests/fuzz_corpus/<name>/.
if(NOT PROOFLINE_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PROOFLINE_FUZZ needs clang (the compiler is ${CMAKE_CXX_COMPILER_ID}); "
                      "use scripts/build fuzz.")
endif()

set(PROOFLINE_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
                              -fno-omit-frame-pointer)

# The libraries the fuzzed code lives in (the claim loader reaches rules, the ledger
# contract and the embedded model through proofline_orchestrator). The physics is
# left out: it is not on any fuzzed path, and instrumenting it would double the
# fuzz build's time in CI.
set(proofline_libraries proofline_common proofline_rules proofline_ledger proofline_models
                        proofline_orchestrator)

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

foreach(name claim_loader_fuzzer rule_parser_fuzzer)
  add_executable(${name} ${name}.cc)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${PROOFLINE_FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${proofline_libraries})
endforeach()
