# Matching takes only graphs: it depends on the MRG data types, never on meshes.
topomatch_layer(match DEPS topomatch_reeb)
target_link_libraries(topomatch_match PRIVATE TBB::tbb)
