add_library(proofline_plot svg_plot.cc)
target_include_directories(proofline_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_plot PUBLIC proofline_common)
