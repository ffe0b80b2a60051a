# Bond graph core: elements, bonds, laws, causality (SCAP) and the compiled equation program.
# Knows nothing about drilling, XML or integrators.
add_library(drillbond_graph
  diagnostics.cc law.cc bond_graph.cc causality.cc model_compiler.cc compiled_model.cc codegen.cc dot.cc eigenvalues.cc)
target_include_directories(drillbond_graph PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/drillbond>)
target_link_libraries(drillbond_graph PUBLIC Boost::headers Eigen3::Eigen muparser::muparser PRIVATE LAPACK::LAPACK ${CMAKE_DL_LIBS})
set_target_properties(drillbond_graph PROPERTIES POSITION_INDEPENDENT_CODE ON)
