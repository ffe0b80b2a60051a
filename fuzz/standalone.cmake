# Adds fuzz/ to a DRILLBOND_FUZZ=ON build even if the top-level CMakeLists.txt does not (yet):
#   cmake ... -DDRILLBOND_FUZZ=ON -DCMAKE_PROJECT_INCLUDE=<src>/fuzz/standalone.cmake
# It defers include(fuzz/CMakeLists.txt) (deferred calls may not add_subdirectory) to the end of the top-level CMakeLists.txt, and does nothing
# when that file already added it.
get_property(_drillbond_fuzz_hooked GLOBAL PROPERTY DRILLBOND_FUZZ_HOOKED)
if(NOT _drillbond_fuzz_hooked AND PROJECT_NAME STREQUAL "drillbond")
  set_property(GLOBAL PROPERTY DRILLBOND_FUZZ_HOOKED ON)
  set(DRILLBOND_FUZZ_DIR ${CMAKE_CURRENT_LIST_DIR})
  function(_drillbond_add_fuzz)
    if(DRILLBOND_FUZZ AND NOT TARGET drillbond_model_fuzzer)
      include(${DRILLBOND_FUZZ_DIR}/CMakeLists.txt)
    endif()
  endfunction()
  cmake_language(DEFER CALL _drillbond_add_fuzz)
endif()
