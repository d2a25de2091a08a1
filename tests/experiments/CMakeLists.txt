topomatch_layer_tests(experiments DEPS topomatch_db topomatch_match topomatch_reeb topomatch_mesh TBB::tbb)
