# A project that embeds opapack's source tree with add_subdirectory and links two modules.
cmake_minimum_required(VERSION 3.25)
project(opapack_embedder LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_subdirectory(${OPAPACK_SOURCE} opapack EXCLUDE_FROM_ALL)
add_executable(embedder main.cpp)
target_link_libraries(embedder PRIVATE opapack::catalog opapack::viz)
