# Reliability tests: run the real `drillbond` binary on bad inputs and on failing / interrupted runs.
# bad_models/NN_name.xml + NN_name.expect (line 1: exit code; "@args ..." optional; other lines:
# substrings the output must contain). One ctest entry per bad model.
drillbond_test(reliability_corpus_tests SOURCES corpus_test.cc reliability_util.cc)
add_dependencies(reliability_corpus_tests drillbond)
drillbond_test(reliability_run_tests SOURCES run_failure_test.cc reliability_util.cc)
add_dependencies(reliability_run_tests drillbond)
# Results on disk: write failures injected with RLIMIT_FSIZE and a tiny tmpfs, refused targets,
# the output-folder lock, plots checked before the run, run.json, number formatting, HDF5.
find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
drillbond_test(reliability_results_tests SOURCES results_on_disk_test.cc reliability_util.cc
  LIBS drillbond_app nlohmann_json::nlohmann_json HDF5::HDF5)
target_compile_definitions(reliability_results_tests PRIVATE DRILLBOND_TEST_VERSION="${PROJECT_VERSION}")
add_dependencies(reliability_results_tests drillbond)
# Input validation (settings, names, sweep and merge files) and the documentation's own commands.
drillbond_test(reliability_input_tests SOURCES input_validation_test.cc reliability_util.cc)
add_dependencies(reliability_input_tests drillbond)
drillbond_test(docs_commands_tests SOURCES docs_commands_test.cc reliability_util.cc COST 1000)
add_dependencies(docs_commands_tests drillbond)
drillbond_test(reliability_crash_tests SOURCES crash_test.cc reliability_util.cc COST 100)
add_dependencies(reliability_crash_tests drillbond)
drillbond_test(reliability_campbell_tests SOURCES campbell_test.cc reliability_util.cc)
add_dependencies(reliability_campbell_tests drillbond)
# The mutation list (tests/mutation/mutations.txt) stays applicable: every entry finds its text once
# in its file, so a code change that moves a mutated line fails here, not in the hour-long mutation run.
add_test(NAME mutation_list COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/mutation_check.py --check-list)
add_test(NAME mutation_list_refuses_stale_entry COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/mutation_check.py
  --check-list --list ${PROJECT_SOURCE_DIR}/tests/mutation/stale_entry.txt)
set_tests_properties(mutation_list_refuses_stale_entry PROPERTIES
  PASS_REGULAR_EXPRESSION "stale_entry.txt:1: 'find' text occurs 0 times in compiler/lowering.cc")
