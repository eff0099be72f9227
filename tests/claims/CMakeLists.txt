proofline_test(claim_loader_test SOURCES claim_loader_test.cc LIBS proofline_orchestrator)
proofline_test(malformed_claims_test SOURCES malformed_claims_test.cc LIBS proofline_orchestrator)
proofline_test(claim_registry_test SOURCES claim_registry_test.cc LIBS proofline_orchestrator)
proofline_test(plan_test SOURCES plan_test.cc agent_locator_test.cc LIBS proofline_orchestrator)
if(TARGET proofline)
  # Drives the real program: register / amend / show / status against a ledger file.
  proofline_test(claim_commands_test SOURCES claim_commands_test.cc
                 LIBS proofline_report proofline_ledger)
  add_dependencies(claim_commands_test proofline)
endif()
