topomatch_layer_tests(api DEPS topomatch_api)
