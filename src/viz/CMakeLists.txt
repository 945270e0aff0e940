opapack_module(viz SOURCES svg_plot.cpp PUBLIC_DEPS opapack::core)
