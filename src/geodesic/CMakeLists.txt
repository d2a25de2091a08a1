topomatch_layer(geodesic DEPS topomatch_mesh)
target_link_libraries(topomatch_geodesic PRIVATE TBB::tbb)
