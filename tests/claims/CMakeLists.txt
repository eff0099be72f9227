proofline_test(claim_loader_test SOURCES claim_loader_test.cc LIBS proofline_claims)
proofline_test(malformed_claims_test SOURCES malformed_claims_test.cc LIBS proofline_claims)
proofline_test(claim_registry_test SOURCES claim_registry_test.cc registered_version_test.cc
               LIBS proofline_claims)
proofline_test(plan_test SOURCES plan_test.cc agent_locator_test.cc LIBS proofline_claims)
# Drives the real program: register / amend / show / status against a ledger file.
proofline_test(claim_commands_test SOURCES claim_commands_test.cc
               LIBS proofline_report proofline_ledger)
add_dependencies(claim_commands_test proofline)
# Concurrent writers, bad claim files and agent identities, as real proofline processes.
foreach(suite register_race bad_claim_files agent_identity)
  proofline_test(${suite}_test SOURCES ${suite}_test.cc LIBS proofline_ledger proofline_common)
  add_dependencies(${suite}_test proofline)
endforeach()
proofline_test(verdict_test SOURCES verdict_test.cc verdict_reader_test.cc LIBS proofline_claims)
proofline_test(verdict_key_test SOURCES verdict_key_test.cc LIBS proofline_claims)
