topomatch_layer_tests(mesh DEPS topomatch_mesh)
