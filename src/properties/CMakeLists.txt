opapack_module(properties SOURCES properties.cpp properties_io.cpp PUBLIC_DEPS opapack::core)
