opapack_module(properties SOURCES properties.cpp PUBLIC_DEPS opapack::core)
