topomatch_layer(common DEPS fmt::fmt)
target_link_libraries(topomatch_common PRIVATE ${CMAKE_DL_LIBS})  # dynamic_library.cpp
