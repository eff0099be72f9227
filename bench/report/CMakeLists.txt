proofline_bench(report_bench SOURCES report_bench.cc LIBS proofline_report proofline_plot)
target_include_directories(report_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
