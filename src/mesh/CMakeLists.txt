topomatch_layer(mesh DEPS topomatch_common)
# assimp is opened with dlopen on the first file in a format other than OFF,
# OBJ, PLY and STL (io_assimp.h): only its headers are used, and its soname
# comes from the imported target, so no program maps libassimp at start-up.
# PUBLIC: mesh/io_assimp.h, which the tests include, includes assimp's C API.
target_include_directories(topomatch_mesh PUBLIC $<TARGET_PROPERTY:assimp::assimp,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(topomatch_mesh PRIVATE TOPOMATCH_ASSIMP_LIBRARY="$<TARGET_SONAME_FILE_NAME:assimp::assimp>")
target_link_libraries(topomatch_mesh PRIVATE ZLIB::ZLIB)
target_link_libraries(topomatch_mesh PRIVATE TBB::tbb)  # parallel short-cut edges (shortcut.cpp)
# Simplification for the articulated figures' rest meshes and Table 1's experiments (modify.h).
target_link_libraries(topomatch_mesh PRIVATE meshoptimizer::meshoptimizer)
