# Writes the git commit into a generated source at build time, so reports name the commit that made them.
# PROJECT_*, not CMAKE_*: when opapack is embedded with add_subdirectory, the top level is another
# project's.
set(OPAPACK_VERSION_CPP ${PROJECT_BINARY_DIR}/generated/version_info.cpp)
add_custom_target(opapack_version_info
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DOUTPUT=${OPAPACK_VERSION_CPP}
    -DVERSION=${PROJECT_VERSION}
    -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake
  BYPRODUCTS ${OPAPACK_VERSION_CPP}
  COMMENT "Recording the git commit")
