# The Python module's tests (pytest, against the module just built and the
# topomatch binary), and its installation into a virtual environment.
# pytest's exit code 5 (no tests collected) fails the test like any other.
add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 900
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:topomatch_python>/..;TOPOMATCH_BIN=$<TARGET_FILE:topomatch>;PYTHONDONTWRITEBYTECODE=1")
add_test(NAME python.venv_install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/venv_install.sh ${PROJECT_BINARY_DIR}
                                           ${Python_EXECUTABLE})
set_tests_properties(python.venv_install PROPERTIES LABELS python TIMEOUT 600)
