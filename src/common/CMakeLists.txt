topomatch_layer(common DEPS fmt::fmt)
