foreach(name claims_report_test explanation_test report_figures_test report_plots_test
             report_section_test shipped_amendments_test synthesis_test)
  # librsvg measures the plots' text (report_plots_test).
  proofline_test(${name} SOURCES ${name}.cc LIBS proofline_report PkgConfig::RSVG)
endforeach()
