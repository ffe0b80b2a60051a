find_package(GTest REQUIRED)
include(GoogleTest)

# drillbond_test(NAME SOURCES... LIBS ...): one GoogleTest executable registered with ctest.
function(drillbond_test name)
  # COST: ctest starts costlier tests first (-j), so a fresh build's long tests do not run last alone.
  cmake_parse_arguments(T "" "COST" "SOURCES;LIBS" ${ARGN})
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    DRILLBOND_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DRILLBOND_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 COST ${T_COST}
    ENVIRONMENT "DRILLBOND_CODEGEN_CACHE=${DRILLBOND_TEST_CODEGEN_CACHE}")
endfunction()

# Each test folder mirrors a source folder.
foreach(dir graph components xml sim plot app reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
