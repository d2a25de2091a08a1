topomatch_layer(mesh DEPS topomatch_common)
target_link_libraries(topomatch_mesh PRIVATE assimp::assimp ZLIB::ZLIB)
target_link_libraries(topomatch_mesh PRIVATE meshoptimizer::meshoptimizer)
target_link_libraries(topomatch_mesh PRIVATE TBB::tbb)  # parallel short-cut edges (shortcut.cpp)
