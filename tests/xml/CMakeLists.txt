drillbond_test(xml_tests SOURCES model_file_test.cc submodel_test.cc LIBS drillbond_xml drillbond_sim)
