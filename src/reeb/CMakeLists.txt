topomatch_layer(reeb DEPS topomatch_mesh topomatch_geodesic)
target_link_libraries(topomatch_reeb PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)
