topomatch_layer(render DEPS topomatch_db topomatch_match topomatch_reeb)
target_include_directories(topomatch_render PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(topomatch_render PRIVATE PkgConfig::OSMESA PkgConfig::CAIRO)
target_link_libraries(topomatch_render PRIVATE Eigen3::Eigen fmt::fmt)
