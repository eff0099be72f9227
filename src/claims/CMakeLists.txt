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
  verdict_key.cc
  verdict_reader.cc
  verdict_record.cc
)
target_include_directories(proofline_claims PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_claims PUBLIC proofline_common proofline_rules proofline_ledger
                                              proofline_models)

# Registration's check of a claim against its robot (model_check.h). Its own library so
# that proofline_claims stays free of MuJoCo and src/ffsm.
add_library(proofline_model_check STATIC model_check.cc)
target_link_libraries(proofline_model_check PUBLIC proofline_claims proofline_ffsm proofline_mjcf)
