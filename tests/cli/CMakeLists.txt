# The programs run as a user runs them: exit statuses, what they print and the
# files they write, checked with independent consumers (xmllint, python3, chromium).
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(source ${cli_tests})
  get_filename_component(name ${source} NAME_WE)
  proofline_test(cli_${name} SOURCES ${source} LIBS nlohmann_json::nlohmann_json proofline_cli_support
                 PkgConfig::RSVG)
  target_compile_definitions(cli_${name} PRIVATE
    PROOFLINE_CLI_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/testdata")
  foreach(program proofline ffsm)
    if(TARGET ${program})
      add_dependencies(cli_${name} ${program})
    endif()
  endforeach()
endforeach()
