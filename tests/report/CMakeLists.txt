# One test executable per *_test.cc, so the report's later suites need no edit here.
file(GLOB report_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(source ${report_tests})
  get_filename_component(name ${source} NAME_WE)
  # librsvg measures the plots' text (report_plots_test).
  proofline_test(${name} SOURCES ${source} LIBS proofline_report PkgConfig::RSVG)
endforeach()
