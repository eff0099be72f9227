proofline_test(studies_test SOURCES ur_ik_test.cc ik_test.cc scaling_test.cc studies_test.cc
               LIBS proofline_ffsm)
