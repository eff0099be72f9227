# The programs run as a user runs them: exit statuses, what they print and the
# files they write, checked with independent consumers (xmllint, python3, chromium).
foreach(name ci_recipe_test conventions_test diff_test everyday_use_test exit_status_test
             html_test map_image_test output_hygiene_test report_test status_gate_test
             text_format_test)
  proofline_test(cli_${name} SOURCES ${name}.cc LIBS nlohmann_json::nlohmann_json
                 proofline_cli_support PkgConfig::RSVG)
  add_dependencies(cli_${name} proofline ffsm)
endforeach()
# The allocator the program links (none under the sanitizers, which bring their own).
if(NOT PROOFLINE_SANITIZE)
  proofline_test(cli_allocator_test SOURCES allocator_test.cc LIBS proofline_cli_support)
  add_dependencies(cli_allocator_test proofline)
endif()
