opapack_module(catalog
  SOURCES object.cpp decomposition.cpp shapes.cpp generator_shapes.cpp generator.cpp builtin.cpp catalog.cpp catalog_io.cpp orientation_cache.cpp
  PUBLIC_DEPS opapack::geometry opapack::properties
  PRIVATE_DEPS ${HACD_LIBRARY} fmt::fmt)
target_include_directories(opapack_catalog SYSTEM PRIVATE ${HACD_INCLUDE_DIR})
