foreach(name claims_report_test explanation_test html_markup_test independence_test
             report_figures_test report_plots_test report_scale_test report_section_test
             shipped_amendments_test synthesis_test claim_contents_test)
  # librsvg measures the plots' text (report_plots_test).
  proofline_test(${name} SOURCES ${name}.cc LIBS proofline_report PkgConfig::RSVG)
endforeach()
# What is shown beside a verdict (mechanism, prior knowledge, independence, resolution),
# through the real program and shell agents.
proofline_test(verdict_context_process_test SOURCES verdict_context_process_test.cc
               LIBS nlohmann_json::nlohmann_json proofline_common)
add_dependencies(verdict_context_process_test proofline)
# Planning's per-process agent hash against bytes swapped between planning and launch.
proofline_test(agent_swap_process_test SOURCES agent_swap_process_test.cc LIBS proofline_report)
add_dependencies(agent_swap_process_test proofline)
