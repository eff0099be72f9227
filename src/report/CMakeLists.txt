# Synthesis: the claim-level verdict algebra (DESIGN §5), CLAIMS.md and its plots.
file(GLOB report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM report_sources ${CMAKE_CURRENT_SOURCE_DIR}/report_section.cc)
# The claim's "report" section on its own: the claim parser checks it at registration
# without depending on the report.
add_library(proofline_report_section STATIC report_section.cc)
target_include_directories(proofline_report_section PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(proofline_report_section PUBLIC proofline_common proofline_rules)
add_library(proofline_report STATIC ${report_sources})
target_include_directories(proofline_report PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_report PUBLIC proofline_claims proofline_ledger proofline_rules
                                              proofline_plot proofline_common proofline_build_info
                                              proofline_report_section)
# Status compares default-model jobs against the embedded model's hash when it exists.
if(TARGET proofline_models)
  target_link_libraries(proofline_report PUBLIC proofline_models)
  target_compile_definitions(proofline_report PRIVATE PROOFLINE_HAVE_DEFAULT_MODEL=1)
endif()
# The HTML view renders CLAIMS.md with cmark-gfm and its table extension (Debian
# libcmark-gfm-dev, libcmark-gfm-extensions-dev).
pkg_check_modules(CMARK_GFM REQUIRED IMPORTED_TARGET libcmark-gfm)
find_library(CMARK_GFM_EXTENSIONS cmark-gfm-extensions REQUIRED)
target_link_libraries(proofline_report PRIVATE PkgConfig::CMARK_GFM ${CMARK_GFM_EXTENSIONS})
