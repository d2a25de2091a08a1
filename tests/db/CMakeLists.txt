topomatch_layer_tests(db DEPS topomatch_db)
