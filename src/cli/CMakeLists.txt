file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(topomatch ${sources})
target_include_directories(topomatch PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomatch PRIVATE topomatch_api topomatch_service CLI11::CLI11 fmt::fmt TBB::tbb topomatch_warnings)

# Generated from the program itself (so they follow its options): the bash
# completion script always, the man page when help2man is installed.
set(TOPOMATCH_COMPLETION ${CMAKE_BINARY_DIR}/topomatch.bash)
add_custom_command(
  OUTPUT ${TOPOMATCH_COMPLETION}
  COMMAND topomatch completion bash > ${TOPOMATCH_COMPLETION}
  DEPENDS topomatch
  COMMENT "bash completion script")
add_custom_target(topomatch_completion ALL DEPENDS ${TOPOMATCH_COMPLETION})
install(FILES ${TOPOMATCH_COMPLETION} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME topomatch)

find_program(HELP2MAN help2man)
if(HELP2MAN)
  set(TOPOMATCH_MAN_PAGE ${CMAKE_BINARY_DIR}/topomatch.1)
  add_custom_command(
    OUTPUT ${TOPOMATCH_MAN_PAGE}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:topomatch> -DHELP2MAN=${HELP2MAN} -DOUT=${TOPOMATCH_MAN_PAGE} -P
            ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
    DEPENDS topomatch ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
    COMMENT "man page (help2man)")
  add_custom_target(topomatch_man ALL DEPENDS ${TOPOMATCH_MAN_PAGE})
  install(FILES ${TOPOMATCH_MAN_PAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man page (scripts/install-deps installs it)")
endif()

# Where `index --dask` finds Python and the package topomatch (cli/python_driver.h).
if(TOPOMATCH_BUILD_PYTHON)
  set(topomatch_cli_python ${Python_EXECUTABLE})
  set(topomatch_cli_python_install ${TOPOMATCH_PYTHON_INSTALL_DIR})
  set(topomatch_cli_python_build ${PROJECT_BINARY_DIR}/src/python)
else()
  set(topomatch_cli_python /usr/bin/python3)
  set(topomatch_cli_python_install "")
  set(topomatch_cli_python_build "")
endif()
target_compile_definitions(
  topomatch PRIVATE TOPOMATCH_PYTHON_EXECUTABLE="${topomatch_cli_python}"
                    TOPOMATCH_PYTHON_INSTALL_DIR="${topomatch_cli_python_install}"
                    TOPOMATCH_PYTHON_BUILD_DIR="${topomatch_cli_python_build}")
