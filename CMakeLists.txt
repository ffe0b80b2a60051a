cmake_minimum_required(VERSION 3.25)
project(drillbond VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DRILLBOND_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DRILLBOND_BUILD_BENCH "Build the Google Benchmark programs" ON)
# Generated code is on by default, so most tests compile the RHS of their models: they keep that
# cache inside the build tree (never the user's home). CI points its builds at one folder: the key
# holds the compiler and flags of the generated C, which are the same whatever the build.
set(DRILLBOND_TEST_CODEGEN_CACHE "${CMAKE_BINARY_DIR}/codegen-cache" CACHE PATH
    "Codegen cache folder of the tests (DRILLBOND_CODEGEN_CACHE in their environment)")
option(DRILLBOND_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(DRILLBOND_FUZZ "Build the libFuzzer target (needs clang)" OFF)
# Unity builds compile each library as a few large translation units, so Eigen, Boost and CLI11 are
# parsed a few times instead of once per file: the drillbond target builds in about half the time.
# File-local helpers must therefore have names unique within their library (CI checks this with
# one unit per library); shared helpers belong in the library's header (components/component.h).
# The Python package (python/, docs/python.md): pybind11 (pybind11-dev) and the system Python's
# headers. CMake must use /usr/bin/python3, not a pyenv or virtualenv python3 earlier on PATH: the
# module is built for, tested with and installed into the system Python. Off by default in
# sanitizer and fuzz builds (an instrumented module cannot load into an uninstrumented python3).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the drillbond package and its tests")
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
set(_drillbond_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND AND NOT DRILLBOND_SANITIZE AND NOT DRILLBOND_FUZZ)
  set(_drillbond_python_default ON)
endif()
option(DRILLBOND_BUILD_PYTHON "Build the drillbond Python package (needs pybind11 and Python 3 headers)" ${_drillbond_python_default})
option(DRILLBOND_UNITY_BUILD "Compile each target as a few combined translation units" ON)
set(CMAKE_UNITY_BUILD ${DRILLBOND_UNITY_BUILD})
if(DRILLBOND_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC takes the .cc files a unity unit #includes for headers and flags every anonymous-namespace
  # type used in a class there (test fixtures, pimpl members); for sources that is not a problem.
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-subobject-linkage>)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 at -O3 reports "literal" + std::string as overlapping memcpy (-Wrestrict), wherever
  # inlining happens to expose it; a false positive fixed in GCC 13 (GCC bug 105329).
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>)
endif()
if(DRILLBOND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(muparser REQUIRED)
find_package(LAPACK REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(Simbody REQUIRED)
find_package(SUNDIALS REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)

# One library per stage; arrows point one way: graph <- components <- xml; graph <- sim; plot stands alone.
# The order below only decides which compile Ninja starts first (it takes ready jobs in manifest
# order): the largest translation units (app/, components/) and the CVODE bundle app/ waits for
# (sim/) go first, so a 2-core build keeps both cores busy to the end.
add_subdirectory(app)
add_subdirectory(sim)
add_subdirectory(components)
add_subdirectory(graph)
add_subdirectory(numerics)
add_subdirectory(compiler)
add_subdirectory(xml)
add_subdirectory(plot)
if(DRILLBOND_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(DRILLBOND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DRILLBOND_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(DRILLBOND_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/install.cmake)
