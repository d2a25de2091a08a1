# Helpers shared by all test executables (paths to ../shared data, temp dirs).
add_library(topomatch_testing STATIC testing/testing.cpp)
target_include_directories(topomatch_testing PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(topomatch_testing PUBLIC GTest::gtest topomatch_mesh)
target_compile_definitions(topomatch_testing PRIVATE TOPOMATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(mesh)
add_subdirectory(geodesic)
add_subdirectory(reeb)
add_subdirectory(match)
add_subdirectory(db)
add_subdirectory(render)
add_subdirectory(cli)
add_subdirectory(experiments)
