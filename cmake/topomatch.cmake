# Shared build settings and the helpers that define one library target per layer.

add_library(topomatch_warnings INTERFACE)
target_compile_options(topomatch_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # g++ 12 reports -Wrestrict falsely inside std::string concatenation at -O3 (GCC bug 105329).
  target_compile_options(topomatch_warnings INTERFACE -Wno-restrict)
endif()
if(TOPOMATCH_WERROR)
  target_compile_options(topomatch_warnings INTERFACE -Werror)
endif()
if(TOPOMATCH_SANITIZE)
  add_compile_options(-fsanitize=${TOPOMATCH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TOPOMATCH_SANITIZE})
endif()

# topomatch_layer(NAME DEPS dep...): library topomatch_NAME from src/NAME/*.cpp.
# Sources are globbed so that layers can grow without editing this file.
function(topomatch_layer name)
  cmake_parse_arguments(L "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)  # a layer still being written
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/empty_layer.cpp "")
    set(sources ${CMAKE_CURRENT_BINARY_DIR}/empty_layer.cpp)
  endif()
  add_library(topomatch_${name} STATIC ${sources})
  # Installed, headers are under include/topomatch/<layer>/ and spelled as in src/.
  target_include_directories(topomatch_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/topomatch>)
  target_link_libraries(topomatch_${name} PUBLIC ${L_DEPS} PRIVATE $<BUILD_INTERFACE:topomatch_warnings>)
  install(TARGETS topomatch_${name} EXPORT topomatchTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          COMPONENT library)
endfunction()

# topomatch_layer_tests(NAME DEPS dep...): one GoogleTest executable from tests/NAME/*.cpp.
function(topomatch_layer_tests name)
  cmake_parse_arguments(L "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_${name} PRIVATE ${L_DEPS} topomatch_testing GTest::gtest_main GTest::gmock topomatch_warnings)
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()
