# WordNet's C library (Debian wordnet-dev) is linked privately; its database comes from wordnet-base.
find_library(WORDNET_LIBRARY wordnet REQUIRED)
find_path(WORDNET_INCLUDE_DIR wn.h REQUIRED)
# cpp-httplib (Debian libcpp-httplib-dev, built with OpenSSL) talks to VLM endpoints.
find_library(HTTPLIB_LIBRARY cpp-httplib REQUIRED)
find_package(OpenSSL REQUIRED)
opapack_module(recognition SOURCES name_parser.cpp wordnet.cpp recognizer.cpp scoring.cpp vlm_backend.cpp labelling.cpp
  PUBLIC_DEPS opapack::properties opapack::geometry
  PRIVATE_DEPS fmt::fmt ${WORDNET_LIBRARY} ${HTTPLIB_LIBRARY} OpenSSL::SSL OpenSSL::Crypto nlohmann_json::nlohmann_json)
target_include_directories(opapack_recognition SYSTEM PRIVATE ${WORDNET_INCLUDE_DIR})
