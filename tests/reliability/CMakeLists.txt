# Reliability tests: run the real `drillbond` binary on bad inputs and on failing / interrupted runs.
# bad_models/NN_name.xml + NN_name.expect (line 1: exit code; "@args ..." optional; other lines:
# substrings the output must contain). One ctest entry per bad model.
drillbond_test(reliability_corpus_tests SOURCES corpus_test.cc reliability_util.cc)
add_dependencies(reliability_corpus_tests drillbond)
drillbond_test(reliability_run_tests SOURCES run_failure_test.cc reliability_util.cc)
add_dependencies(reliability_run_tests drillbond)
drillbond_test(reliability_crash_tests SOURCES crash_test.cc reliability_util.cc)
add_dependencies(reliability_crash_tests drillbond)
