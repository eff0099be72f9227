proofline_test(ffsm_kinematics_test SOURCES kinematics_test.cc LIBS proofline_ffsm)
proofline_test(ffsm_free_flyer_test SOURCES free_flyer_test.cc LIBS proofline_ffsm)
proofline_test(ffsm_determinant_test SOURCES determinant_test.cc LIBS proofline_ffsm)
proofline_test(ffsm_conditioning_test SOURCES conditioning_test.cc LIBS proofline_ffsm)
proofline_test(ffsm_sigma_min_test SOURCES sigma_min_test.cc LIBS proofline_ffsm)
proofline_test(ffsm_mjcf_loader_test SOURCES mjcf_loader_test.cc LIBS proofline_ffsm)
proofline_test(ffsm_cli_test SOURCES cli_test.cc LIBS proofline_ffsm)
add_dependencies(ffsm_cli_test ffsm)
proofline_test(ffsm_mjcf_geometry_bounds_test SOURCES mjcf_geometry_bounds_test.cc LIBS proofline_ffsm)
proofline_test(studies_test SOURCES ur_ik_test.cc ik_test.cc scaling_test.cc studies_test.cc
               LIBS proofline_ffsm)
# Runs the ffsm program itself; build it first.
proofline_test(ffsm_studies_cli_test SOURCES ffsm_cli_test.cc LIBS nlohmann_json::nlohmann_json)
add_dependencies(ffsm_studies_cli_test ffsm)
