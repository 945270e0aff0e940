# The planning service: request handling over the modules' public API (service.hpp) and its
# HTTP transport (cpp-httplib, Debian libcpp-httplib-dev, built with OpenSSL).
find_library(HTTPLIB_LIBRARY cpp-httplib REQUIRED)
find_package(OpenSSL REQUIRED)
opapack_module(service SOURCES service.cpp request_fields.cpp http_server.cpp
  PUBLIC_DEPS opapack::catalog nlohmann_json::nlohmann_json
  PRIVATE_DEPS opapack::eval opapack::packing opapack::properties opapack::geometry fmt::fmt ${HTTPLIB_LIBRARY} OpenSSL::SSL OpenSSL::Crypto)
