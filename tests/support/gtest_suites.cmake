# Registers one ctest test per gtest suite of a test program (tests/CMakeLists.txt,
# proofline_test_suites). Run after the program is linked:
#   cmake -D program=BIN -D folder=NAME -D ctest_file=OUT -D working_directory=DIR
#         -D junit_dir=DIR -D properties="PROP|VALUE|..." -P gtest_suites.cmake
# A suite runs as `BIN --gtest_filter=Suite.*`, so its SetUpTestSuite runs once; each
# TEST's result goes to junit_dir/Suite.xml.
execute_process(COMMAND "${program}" --gtest_list_tests
                OUTPUT_VARIABLE listing ERROR_VARIABLE errors RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${program} --gtest_list_tests failed (${status}):\n${errors}")
endif()
string(REPLACE "|" ";" properties "${properties}")
string(REPLACE ";" "\\;" listing "${listing}")
string(REPLACE "\n" ";" lines "${listing}")
set(script "# Generated from ${program} --gtest_list_tests; do not edit.\n")
set(suites)
foreach(line IN LISTS lines)
  # A suite line starts in column 0 and ends in '.', maybe followed by "  # TypeParam = ...".
  if(line MATCHES "^([^ #][^ ]*)\\.( .*)?$")
    set(suite "${CMAKE_MATCH_1}")
    list(APPEND suites "${suite}")
    string(REPLACE "/" "_" junit_name "${suite}")
    string(APPEND script
      "add_test([==[${folder}/${suite}]==] [==[${program}]==] [==[--gtest_filter=${suite}.*]==] "
      "[==[--gtest_output=xml:${junit_dir}/${junit_name}.xml]==])\n"
      "set_tests_properties([==[${folder}/${suite}]==] PROPERTIES WORKING_DIRECTORY "
      "[==[${working_directory}]==]")
    foreach(item IN LISTS properties)
      string(APPEND script " [==[${item}]==]")
    endforeach()
    string(APPEND script ")\n")
  endif()
endforeach()
if(NOT suites)
  message(FATAL_ERROR "${program} --gtest_list_tests lists no test suite")
endif()
file(WRITE "${ctest_file}" "${script}")
