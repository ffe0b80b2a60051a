# Reliability tests: run the real `drillbond` binary on bad inputs and on failing / interrupted runs.
# bad_models/NN_name.xml + NN_name.expect (line 1: exit code; "@args ..." optional; other lines:
# substrings the output must contain). One ctest entry per bad model.
drillbond_test(reliability_corpus_tests SOURCES corpus_test.cc reliability_util.cc)
add_dependencies(reliability_corpus_tests drillbond)
drillbond_test(reliability_run_tests SOURCES run_failure_test.cc reliability_util.cc)
add_dependencies(reliability_run_tests drillbond)
# Input validation (settings, names, sweep and merge files) and the documentation's own commands.
drillbond_test(reliability_input_tests SOURCES input_validation_test.cc reliability_util.cc)
add_dependencies(reliability_input_tests drillbond)
drillbond_test(docs_commands_tests SOURCES docs_commands_test.cc reliability_util.cc)
add_dependencies(docs_commands_tests drillbond)
