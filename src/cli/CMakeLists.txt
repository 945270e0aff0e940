find_package(CLI11 REQUIRED)
add_executable(opapack main.cpp options.cpp
  commands/pack.cpp commands/eval.cpp commands/experiment.cpp commands/train.cpp commands/catalog.cpp commands/recognize.cpp commands/cell.cpp commands/serve.cpp)
target_link_libraries(opapack PRIVATE opapack::eval opapack::learning opapack::viz opapack::catalog opapack::recognition opapack::cell opapack::service CLI11::CLI11 fmt::fmt)
opapack_set_warnings(opapack)
set_target_properties(opapack PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
