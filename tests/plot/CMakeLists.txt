drillbond_test(plot_tests
  SOURCES decimate_test.cpp figure_test.cpp
  LIBS drillbond_plot tinyxml2::tinyxml2)
