# A project outside opapack's tree that uses an installed opapack through its CMake package.
cmake_minimum_required(VERSION 3.25)
project(opapack_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(opapack 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE opapack::opapack)
