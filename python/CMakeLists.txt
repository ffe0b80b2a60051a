# The drillbond Python package. <build>/python/drillbond/ holds the package's .py files and the
# compiled _core module, so PYTHONPATH=<build>/python imports it from the build tree; `cmake
# --install` puts the same folder in the system Python's dist-packages under the prefix.
pybind11_add_module(drillbond_python MODULE module.cc)
set_target_properties(drillbond_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/drillbond)
# The module links the app library (runs, sweeps, mode tables) and with it every lower library.
# A shared module holds only position-independent code, so they are compiled with -fPIC when the
# package is built (sim/ always is).
target_link_libraries(drillbond_python PRIVATE drillbond_app)
set_target_properties(drillbond_app drillbond_xml drillbond_components drillbond_compiler drillbond_numerics drillbond_graph drillbond_plot
  PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB DRILLBOND_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/drillbond/*.py)
foreach(f IN LISTS DRILLBOND_PY_FILES)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${PROJECT_BINARY_DIR}/python/drillbond/${name} COPYONLY)
endforeach()

# lib/pythonX.Y/dist-packages on Debian (site-packages elsewhere): with the prefix /usr/local that
# is a folder on the system Python's sys.path.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import sys, sysconfig; d = 'dist-packages' if 'dist-packages' in sysconfig.get_path('platlib') else 'site-packages'; print(f'lib/python{sys.version_info[0]}.{sys.version_info[1]}/{d}')"
  OUTPUT_VARIABLE _drillbond_py_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
set(DRILLBOND_PYTHON_INSTALL_DIR ${_drillbond_py_dir} CACHE STRING "Install folder of the Python package, relative to the prefix")
install(TARGETS drillbond_python LIBRARY DESTINATION ${DRILLBOND_PYTHON_INSTALL_DIR}/drillbond)
install(FILES ${DRILLBOND_PY_FILES} DESTINATION ${DRILLBOND_PYTHON_INSTALL_DIR}/drillbond)

if(DRILLBOND_BUILD_TESTS)
  # One ctest entry per pytest file, run by the system Python on the build tree's package. pytest
  # exits 5 when it collects no test (a file whose tests all need a missing package is skipped,
  # not failed). No cache or bytecode is written into the source tree.
  enable_testing()  # this folder comes before the top level's enable_testing()
  file(GLOB DRILLBOND_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t IN LISTS DRILLBOND_PY_TESTS)
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python_${name} PROPERTIES
      SKIP_RETURN_CODE 5
      TIMEOUT 300
      COST 50
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DRILLBOND_CLI=$<TARGET_FILE:drillbond>;DRILLBOND_SOURCE_DIR=${PROJECT_SOURCE_DIR};DRILLBOND_BINARY_DIR=${PROJECT_BINARY_DIR};DRILLBOND_PYTHON_INSTALL_DIR=${DRILLBOND_PYTHON_INSTALL_DIR};DRILLBOND_CODEGEN_CACHE=${DRILLBOND_TEST_CODEGEN_CACHE}")
  endforeach()
endif()
