find_package(EXPAT REQUIRED)
proofline_test(plot_test SOURCES svg_plot_test.cc LIBS proofline_plot EXPAT::EXPAT)
# Text boxes measured by librsvg (the renderer ffsm map --image uses).
proofline_test(plot_fit_test SOURCES svg_fit_test.cc LIBS proofline_plot PkgConfig::RSVG)
