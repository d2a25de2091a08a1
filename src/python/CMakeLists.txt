# The Python package `topomatch` (pybind11 from Debian, numpy at run time): the
# compiled module topomatch._core and the pure-Python files of topomatch/
# (__init__.py, distributed.py). A front end like cli/: it links topomatch_api
# and calls only api/api.h, api/json.h and api/parts.h (docs/python.md).
# NO_EXTRAS: no LTO (the layers are not LTO objects; it only lengthens the link).
pybind11_add_module(topomatch_python MODULE NO_EXTRAS module.cpp mrg.cpp compare.cpp database.cpp distributed.cpp)
# The package is laid out in the build tree as installed: build/src/python/topomatch/,
# so that PYTHONPATH=build/src/python imports it.
set(topomatch_package_dir ${CMAKE_CURRENT_BINARY_DIR}/topomatch)
set_target_properties(topomatch_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${topomatch_package_dir})
target_include_directories(topomatch_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomatch_python PRIVATE topomatch_api nlohmann_json::nlohmann_json fmt::fmt TBB::tbb
                                               topomatch_warnings)
set(topomatch_python_sources topomatch/__init__.py topomatch/distributed.py)
foreach(file ${topomatch_python_sources})
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
endforeach()
# Installed into TOPOMATCH_PYTHON_INSTALL_DIR/topomatch (default: this interpreter's
# platform site-packages, below CMAKE_INSTALL_PREFIX), component "python".
install(TARGETS topomatch_python LIBRARY DESTINATION ${TOPOMATCH_PYTHON_INSTALL_DIR}/topomatch COMPONENT python)
install(FILES ${topomatch_python_sources} DESTINATION ${TOPOMATCH_PYTHON_INSTALL_DIR}/topomatch COMPONENT python)
