drillbond_test(graph_tests
  SOURCES law_test.cc causality_test.cc equations_test.cc networks_test.cc shared_program_test.cc switching_test.cc
    constant_expression_memo_test.cc probe_program_test.cc
  LIBS drillbond_compiler)
