# Synthesis: the claim-level verdict algebra (docs/design.md §5), CLAIMS.md and its plots.
add_library(proofline_report STATIC
  claims_report.cc
  claims_report_facts.cc
  diff.cc
  explanation.cc
  gating.cc
  html_markup.cc
  html_report.cc
  independence.cc
  prior_knowledge.cc
  report_figures.cc
  report_files.cc
  report_input.cc
  synthesis.cc
  synthesis_input.cc
)
target_include_directories(proofline_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_report PUBLIC proofline_claims proofline_ledger proofline_rules
                                              proofline_plot proofline_common proofline_build_info
                                              proofline_models Threads::Threads)
# The HTML view renders CLAIMS.md with cmark-gfm and its table extension (Debian
# libcmark-gfm-dev, libcmark-gfm-extensions-dev).
pkg_check_modules(CMARK_GFM REQUIRED IMPORTED_TARGET libcmark-gfm)
find_library(CMARK_GFM_EXTENSIONS cmark-gfm-extensions REQUIRED)
target_link_libraries(proofline_report PRIVATE PkgConfig::CMARK_GFM ${CMARK_GFM_EXTENSIONS})
