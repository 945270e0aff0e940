cmake_minimum_required(VERSION 3.25)
project(opapack VERSION 0.1.0 LANGUAGES CXX)

# Embeddable: when opapack is a subproject, tests, benchmarks and the CLI are off by default.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(OPAPACK_MAIN_PROJECT ON)
else()
  set(OPAPACK_MAIN_PROJECT OFF)
endif()
option(OPAPACK_BUILD_TESTS "Build the unit tests" ${OPAPACK_MAIN_PROJECT})
option(OPAPACK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${OPAPACK_MAIN_PROJECT})
option(OPAPACK_BUILD_CLI "Build the opapack command" ON)
option(OPAPACK_BUILD_VIEWER "Bundle the HTML viewer page (three.js from npm at build time; needs npm)" ON)
option(OPAPACK_WERROR "Treat warnings in opapack's own targets as errors" OFF)
option(OPAPACK_SANITIZE "Instrument opapack's libraries, programs and tests with ASan and UBSan (scripts/sanitize_tests.sh)" OFF)
option(OPAPACK_FUZZ "Build the libFuzzer targets in fuzz/ (clang), with opapack's code instrumented by ASan and UBSan" OFF)
option(OPAPACK_BUILD_PYTHON "Build the Python module (pybind11) into <build>/python/opapack" ${OPAPACK_MAIN_PROJECT})
option(OPAPACK_INSTALL "Generate install rules (libraries, headers, the CLI, models and data, CMake package)" ${OPAPACK_MAIN_PROJECT})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Project defaults only at the top level: an embedding project keeps its own build type.
if(OPAPACK_MAIN_PROJECT AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The Python module is a shared object that links the module libraries, so they are built as
# position-independent code; without semantic interposition, GCC still inlines across their
# functions as it does for an executable.
if(OPAPACK_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND OPAPACK_MAIN_PROJECT)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(OpapackWarnings)
include(OpapackVersion)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(fcl REQUIRED)
find_package(Threads REQUIRED)
# Text formatting without fixed buffers (Debian libfmt-dev).
find_package(fmt REQUIRED)
# The cell's point-cloud registration. Found here, not in src/cell: its imported target must be
# visible wherever the (static) cell library is linked.
find_package(Open3D REQUIRED)
find_package(OpenMP REQUIRED)
# Bullet's HACD (libbullet-extras-dev) has no CMake package: locate it directly.
find_path(HACD_INCLUDE_DIR hacdHACD.h PATH_SUFFIXES bullet/HACD REQUIRED)
find_path(BULLET_DYNAMICS_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
find_library(HACD_LIBRARY HACD REQUIRED)

if(OPAPACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OPAPACK_FUZZ needs clang (CXX=clang++), which brings libFuzzer: scripts/fuzz.sh sets it up")
  endif()
  # Everything below is instrumented, so that a parser's out-of-bounds read or UB is a finding.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(OPAPACK_FUZZ OR OPAPACK_SANITIZE)
  # Any UB is an error that stops the program, so that neither a test nor the fuzzer passes over it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_subdirectory(src/core)
add_subdirectory(src/geometry)
add_subdirectory(src/properties)
add_subdirectory(src/catalog)
add_subdirectory(src/packing)
add_subdirectory(src/sim)
add_subdirectory(src/recognition)
add_subdirectory(src/learning)
add_subdirectory(src/viz)
add_subdirectory(src/eval)
add_subdirectory(src/cell)
add_subdirectory(src/service)
if(OPAPACK_BUILD_CLI)
  add_subdirectory(src/cli)
endif()
if(OPAPACK_BUILD_PYTHON)
  add_subdirectory(src/python)
endif()
if(OPAPACK_FUZZ)
  add_subdirectory(fuzz)
endif()

# The build tree's programs find the source tree's data and models through share/opapack,
# laid out as an installation is (core/paths.hpp): nothing of the source tree is compiled in.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/opapack)
foreach(folder IN ITEMS data models)
  if(NOT EXISTS ${CMAKE_BINARY_DIR}/share/opapack/${folder})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${CMAKE_BINARY_DIR}/share/opapack/${folder} SYMBOLIC)
  endif()
endforeach()

if(OPAPACK_INSTALL)
  include(OpapackInstall)
endif()

if(OPAPACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OPAPACK_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
