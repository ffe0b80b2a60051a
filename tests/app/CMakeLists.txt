drillbond_test(app_tests SOURCES app_test.cc mechanical_modes_test.cc mode_classification_test.cc time_window_test.cc static_test.cc bha_static_test.cc upgrade_test.cc LIBS drillbond_app tinyxml2::tinyxml2)
# The tests run the command-line tool itself (exit codes, files on disk).
add_dependencies(app_tests drillbond)
drillbond_test(sweep_reuse_tests SOURCES sweep_reuse_test.cc LIBS drillbond_app)
add_dependencies(sweep_reuse_tests drillbond)
drillbond_test(energy_audit_skip_tests SOURCES energy_audit_skip_test.cc LIBS drillbond_app)
drillbond_test(bha_torque_cli_tests SOURCES bha_torque_cli_test.cc)
add_dependencies(bha_torque_cli_tests drillbond)
