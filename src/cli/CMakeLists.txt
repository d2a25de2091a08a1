file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(topomatch ${sources})
target_include_directories(topomatch PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomatch PRIVATE topomatch_render topomatch_db topomatch_match topomatch_reeb
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt TBB::tbb topomatch_warnings)
