# Bond graph: elements, bonds, laws (muParser expressions), causality (SCAP), DOT.
# Knows nothing about compiling, drilling, XML or integrators; muParser stays inside law.cc. Links
# numerics for the state history that delay() in expressions reads.
add_library(drillbond_graph diagnostics.cc law.cc switching.cc bond_graph.cc causality.cc dot.cc)
target_include_directories(drillbond_graph PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/drillbond>)
target_link_libraries(drillbond_graph PRIVATE muparser::muparser drillbond_numerics)
set_target_properties(drillbond_graph PROPERTIES POSITION_INDEPENDENT_CODE ON)
