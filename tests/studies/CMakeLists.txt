proofline_test(studies_test SOURCES ur_ik_test.cc ik_test.cc scaling_test.cc studies_test.cc
               LIBS proofline_ffsm)
# Runs the ffsm program itself; build it first.
proofline_test(ffsm_studies_cli_test SOURCES ffsm_cli_test.cc LIBS nlohmann_json::nlohmann_json)
add_dependencies(ffsm_studies_cli_test ffsm)
