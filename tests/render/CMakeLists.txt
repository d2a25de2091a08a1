topomatch_layer_tests(render DEPS topomatch_render)
# test_cairo_api.cpp reads the entry-point list of render/cairo_api.h, which
# needs cairo's headers; the library itself is not linked.
target_include_directories(test_render PRIVATE ${CAIRO_INCLUDE_DIRS})
