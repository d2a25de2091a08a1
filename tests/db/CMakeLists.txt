topomatch_layer_tests(db DEPS topomatch_db)

# A minimal `index` for the crash-safety test, which SIGKILLs it mid-run; it
# needs nothing of the CLI. Lives in driver/ so that the test glob skips it.
add_executable(db_index_driver driver/index_driver.cpp)
target_include_directories(db_index_driver PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(db_index_driver PRIVATE topomatch_db topomatch_warnings)
if(TARGET test_db)
  add_dependencies(test_db db_index_driver)
  target_compile_definitions(test_db PRIVATE TOPOMATCH_DB_INDEX_DRIVER="$<TARGET_FILE:db_index_driver>")
endif()
