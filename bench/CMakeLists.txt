# Benchmarks (docs/performance.md). Built with -DDRILLBOND_BUILD_BENCH=ON (the default).
#   cmake --build <build> --target drillbond_bench drillbond_bench_scaling drillbond_bench_sweep drillbond_bench_whole_string
#   <build>/bench/drillbond_bench            full run (~10 min on 2 cores)
#   <build>/bench/drillbond_bench --smoke    CI smoke: one iteration each, short runs
#   ctest --test-dir <build> -L bench        the smoke of every benchmark binary (~6 s CPU)
find_package(benchmark REQUIRED)
find_package(Boost 1.74 REQUIRED)

# The hand-written Simbody System (C++17: Simbody 3.7 headers do not compile as C++20 with GCC 12).
add_library(drillbond_bench_simbody STATIC simbody_hand.cc)
target_include_directories(drillbond_bench_simbody PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(drillbond_bench_simbody SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(drillbond_bench_simbody PRIVATE SimTKcommon SimTKmath)
set_source_files_properties(simbody_hand.cc PROPERTIES COMPILE_OPTIONS "-std=c++17")

add_executable(drillbond_bench bench_main.cc alloc_counter.cc)
set_target_properties(drillbond_bench PROPERTIES ENABLE_EXPORTS ON)  # symbol names in DRILLBOND_ALLOC_TRACE stacks
target_link_libraries(drillbond_bench PRIVATE drillbond_xml drillbond_sim drillbond_bench_simbody SimTKcommon SimTKmath
                      Boost::headers benchmark::benchmark Threads::Threads)

add_executable(drillbond_bench_scaling scaling_report.cc)
target_link_libraries(drillbond_bench_scaling PRIVATE drillbond_xml drillbond_plot)

# Compile once, run many: build/compile cost per sweep case vs the simulation, 1 vs 2 threads.
add_executable(drillbond_bench_sweep sweep_report.cc)
target_link_libraries(drillbond_bench_sweep PRIVATE drillbond_app)
target_compile_definitions(drillbond_bench_sweep PRIVATE DRILLBOND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Scale: the coupled whole-string model at 3000 m / 300 segments / 16 modes per plane, segments and modes halved
# and doubled (build, compile, memory, RHS, CPU per simulated second).
add_executable(drillbond_bench_whole_string whole_string_report.cc)
target_link_libraries(drillbond_bench_whole_string PRIVATE drillbond_xml drillbond_sim)
target_compile_definitions(drillbond_bench_whole_string PRIVATE
  DRILLBOND_WHOLE_STRING_MODEL="${PROJECT_SOURCE_DIR}/models/vibration_assisted_drilling.xml")

# Smoke test for CI, only when the test suite is configured too (ctest -L bench).
if(DRILLBOND_BUILD_TESTS)
  add_test(NAME bench_smoke COMMAND drillbond_bench --smoke)
  add_test(NAME bench_sweep_smoke COMMAND drillbond_bench_sweep --smoke)
  add_test(NAME bench_whole_string_smoke COMMAND drillbond_bench_whole_string --smoke)
  add_test(NAME bench_study_smoke COMMAND drillbond_bench_study --smoke)
  add_test(NAME bench_scaling_smoke COMMAND drillbond_bench_scaling ${CMAKE_CURRENT_BINARY_DIR}/scaling_smoke.csv
                                            ${CMAKE_CURRENT_BINARY_DIR}/scaling_smoke 1000)
  set_tests_properties(bench_smoke bench_sweep_smoke bench_whole_string_smoke bench_study_smoke bench_scaling_smoke
                       PROPERTIES LABELS bench TIMEOUT 600
                       ENVIRONMENT "DRILLBOND_CODEGEN_CACHE=${DRILLBOND_TEST_CODEGEN_CACHE}")
endif()

# The vibration-assisted drilling study model, 10 s simulated per case (docs/studies/vibration-assisted-drilling.md).
add_executable(drillbond_bench_study study_vibration_assisted.cc)
target_compile_definitions(drillbond_bench_study PRIVATE
  DRILLBOND_STUDY_MODEL="${PROJECT_SOURCE_DIR}/models/vibration_assisted_drilling.xml")
target_link_libraries(drillbond_bench_study PRIVATE drillbond_xml drillbond_sim benchmark::benchmark)
