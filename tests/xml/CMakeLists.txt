drillbond_test(xml_tests SOURCES model_file_test.cc submodel_test.cc build_errors_test.cc units_test.cc delay_expression_test.cc
  probe_program_xml_test.cc LIBS drillbond_xml drillbond_sim)
# Generated code against the interpreter; also runs the CLI (--codegen, `drillbond codegen`).
drillbond_test(codegen_tests SOURCES codegen_test.cc LIBS drillbond_xml drillbond_sim Threads::Threads)
add_dependencies(codegen_tests drillbond)
