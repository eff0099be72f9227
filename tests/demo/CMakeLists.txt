# The whole demo on the shipped claims, driven through the programs.
proofline_test(demo_test SOURCES demo_test.cc LIBS proofline_ledger proofline_common)
add_dependencies(demo_test proofline ffsm-study rebuild-linear rebuild-cubic rebuild-mujoco
                 skeptic-mass-scaling skeptic-standoff skeptic-mechanism resolved-rate-mujoco
                 resolved-rate-ffsm)
