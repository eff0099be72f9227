# The vocabulary shared by the executors and the report: claims, their registry in the
# ledger, job plans and verdict records. Nothing here runs an agent.
add_library(proofline_claims STATIC
  agent_identity.cc
  agent_locator.cc
  claim.cc
  claim_registry.cc
  explained_by.cc
  plan.cc
  report_section.cc
  verdict.cc
  verdict_record.cc
)
target_include_directories(proofline_claims PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_claims PUBLIC proofline_common proofline_rules proofline_ledger
                                              proofline_models)
