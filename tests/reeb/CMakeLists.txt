topomatch_layer_tests(reeb DEPS topomatch_reeb)
