# The job document's typed accessors and their messages.
proofline_test(agents_job_test SOURCES job_test.cc LIBS proofline_agent_support)
# The agents run as real processes on job documents planned from the shipped claims.
if(NOT TARGET proofline_orchestrator OR NOT TARGET ffsm-study)
  return()
endif()
proofline_test(agents_process_test SOURCES agents_process_test.cc agent_runner.cc
               LIBS proofline_orchestrator)
add_dependencies(agents_process_test rebuild-linear rebuild-cubic rebuild-mujoco
                 skeptic-mass-scaling skeptic-standoff skeptic-mechanism ffsm-study)
proofline_test(agents_agreement_test SOURCES agents_agreement_test.cc agent_runner.cc
               LIBS proofline_orchestrator)
add_dependencies(agents_agreement_test rebuild-linear rebuild-cubic rebuild-mujoco ffsm-study)
proofline_test(study_any_model_test SOURCES study_any_model_test.cc agent_runner.cc
               LIBS proofline_orchestrator proofline_agent_mujoco)
add_dependencies(study_any_model_test proofline rebuild-linear rebuild-cubic rebuild-mujoco
                 skeptic-mass-scaling skeptic-standoff skeptic-mechanism ffsm-study)
# Points on a continuous axis refined off the grid by both ffsm-study engines.
proofline_test(agents_continuous_metrics_test SOURCES continuous_metrics_test.cc agent_runner.cc
               LIBS proofline_orchestrator)
add_dependencies(agents_continuous_metrics_test ffsm-study)
# The closed-loop resolved-rate agents of elbow-parks-near-zero, MuJoCo and src/ffsm.
proofline_test(agents_resolved_rate_test SOURCES resolved_rate_test.cc agent_runner.cc
               LIBS proofline_orchestrator)
add_dependencies(agents_resolved_rate_test resolved-rate-mujoco resolved-rate-ffsm)
