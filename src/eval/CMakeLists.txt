opapack_module(eval SOURCES evaluation.cpp experiment.cpp PUBLIC_DEPS opapack::packing PRIVATE_DEPS opapack::sim opapack::learning opapack::viz)
