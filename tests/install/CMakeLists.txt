# Consumer project for CI: checks that find_package(drillbond) works after cmake --install.
cmake_minimum_required(VERSION 3.25)
project(consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(drillbond REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE drillbond::xml drillbond::sim drillbond::app)
