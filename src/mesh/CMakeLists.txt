topomatch_layer(mesh DEPS topomatch_common)
target_link_libraries(topomatch_mesh PRIVATE assimp::assimp ZLIB::ZLIB)
