topomatch_layer(render DEPS topomatch_db topomatch_match topomatch_reeb)
target_include_directories(topomatch_render PRIVATE ${OSMESA_INCLUDE_DIRS} ${CAIRO_INCLUDE_DIRS})
# OSMesa and cairo are opened with dlopen on the first picture (osmesa.h,
# cairo_api.h): only their headers are used here, so programs that draw nothing
# never map libOSMesa and libLLVM, nor cairo and its ~20 dependencies.
target_link_libraries(topomatch_render PRIVATE Eigen3::Eigen fmt::fmt)
