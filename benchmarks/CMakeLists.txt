find_package(benchmark REQUIRED)

add_library(opapack_bench_support STATIC support/bench_context.cpp support/bench_main.cpp)
target_include_directories(opapack_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(opapack_bench_support PUBLIC opapack::core benchmark::benchmark)
opapack_set_warnings(opapack_bench_support)

# One benchmark program per module: benchmarks/<module>/*.cpp -> bench_<module>.
function(opapack_benchmark module)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  add_executable(bench_${module} ${sources})
  target_link_libraries(bench_${module} PRIVATE ${ARG_LIBS} opapack_bench_support)
  target_compile_definitions(bench_${module} PRIVATE OPAPACK_YCB_DIR="${PROJECT_SOURCE_DIR}/../shared/datasets/ycb")
  opapack_set_warnings(bench_${module})
endfunction()

opapack_benchmark(geometry LIBS opapack::catalog)
opapack_benchmark(packing LIBS opapack::packing)
opapack_benchmark(sim LIBS opapack::sim)
opapack_benchmark(learning LIBS opapack::learning)
opapack_benchmark(cell LIBS opapack::cell opapack::catalog)
opapack_benchmark(recognition LIBS opapack::recognition)
# The learning benchmarks time OPA-Net itself, through the module's internal header.
find_package(Torch REQUIRED)
target_include_directories(bench_learning SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
target_include_directories(bench_learning PRIVATE ${PROJECT_SOURCE_DIR}/src/learning)
target_link_libraries(bench_learning PRIVATE ${TORCH_LIBRARIES})
