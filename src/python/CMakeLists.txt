# The Python module (docs/python.md): pybind11 over the public API of eval, learning, catalog and
# recognition, built into <build>/python/opapack beside the package's Python files, so that
# PYTHONPATH=<build>/python imports it. Debian's interpreter is preferred: its python3-numpy and
# python3-pytest run the tests (the module's ABI is the same for every CPython of its version).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(OPAPACK_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/opapack)
pybind11_add_module(opapack_python MODULE NO_EXTRAS module.cpp conversions.cpp environment_bindings.cpp)
set_target_properties(opapack_python PROPERTIES OUTPUT_NAME _opapack LIBRARY_OUTPUT_DIRECTORY ${OPAPACK_PYTHON_DIR})
target_link_libraries(opapack_python PRIVATE opapack::eval opapack::learning opapack::catalog opapack::recognition opapack::packing fmt::fmt)
opapack_set_warnings(opapack_python)

set(copied)
foreach(file IN ITEMS opapack/__init__.py opapack/_errors.py)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${file} ${CMAKE_BINARY_DIR}/python/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  list(APPEND copied ${CMAKE_BINARY_DIR}/python/${file})
endforeach()
add_custom_target(opapack_python_package ALL DEPENDS ${copied})
add_dependencies(opapack_python opapack_python_package)
# The interpreter the tests run with.
set(OPAPACK_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "")
