# The command-line tool: ties xml/ (models), sim/ (integration), plot/ (figures) together.
file(GLOB DRILLBOND_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM DRILLBOND_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(drillbond_app STATIC ${DRILLBOND_APP_SOURCES})
target_include_directories(drillbond_app PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/drillbond>)
find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
target_link_libraries(drillbond_app PUBLIC drillbond_xml drillbond_sim drillbond_plot CLI11::CLI11 Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json HDF5::HDF5 tinyxml2::tinyxml2)
target_compile_definitions(drillbond_app PUBLIC DRILLBOND_VERSION="${PROJECT_VERSION}")
# One unity translation unit for the whole library: CLI11 (header-only) costs about 5 s per unit.
set_target_properties(drillbond_app PROPERTIES UNITY_BUILD_BATCH_SIZE 0)
add_executable(drillbond main.cc)
target_link_libraries(drillbond PRIVATE drillbond_app)
