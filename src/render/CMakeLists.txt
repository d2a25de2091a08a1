topomatch_layer(render DEPS topomatch_db topomatch_match topomatch_reeb)
target_include_directories(topomatch_render PRIVATE ${STB_INCLUDE_DIR} ${OSMESA_INCLUDE_DIRS})
# OSMesa is opened with dlopen on the first picture (osmesa.h): only its headers
# are used here, so programs that draw nothing never map libOSMesa and libLLVM.
target_link_libraries(topomatch_render PRIVATE PkgConfig::CAIRO)
target_link_libraries(topomatch_render PRIVATE Eigen3::Eigen fmt::fmt)
