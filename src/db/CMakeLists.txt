topomatch_layer(db DEPS topomatch_descriptors topomatch_match topomatch_reeb)
target_link_libraries(topomatch_db PRIVATE SQLite::SQLite3 TBB::tbb nlohmann_json::nlohmann_json)
target_link_libraries(topomatch_db PRIVATE ZLIB::ZLIB)  # D2 blob checksum (d2.cpp)
