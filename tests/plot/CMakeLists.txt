find_package(EXPAT REQUIRED)
proofline_test(plot_test SOURCES svg_plot_test.cc LIBS proofline_plot EXPAT::EXPAT)
