# The whole demo on the shipped claims, driven through the programs (issue 7).
if(TARGET proofline AND TARGET proofline_ledger)
  proofline_test(demo_test SOURCES demo_test.cc LIBS proofline_ledger proofline_common)
  add_dependencies(demo_test proofline)
  if(TARGET ffsm-study)
    add_dependencies(demo_test ffsm-study rebuild-linear rebuild-cubic rebuild-mujoco
                     skeptic-mass-scaling skeptic-standoff skeptic-mechanism)
  endif()
endif()
