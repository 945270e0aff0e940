opapack_module(eval SOURCES evaluation.cpp experiment.cpp catalog_stats.cpp training_plots.cpp PUBLIC_DEPS opapack::packing PRIVATE_DEPS opapack::sim opapack::learning opapack::viz fmt::fmt)
