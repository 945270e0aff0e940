# libFuzzer targets (clang only; -DOPAPACK_FUZZ=ON, which also instruments the libraries with
# ASan and UBSan). scripts/fuzz.sh builds and runs them; fuzz/corpus/<target>/ holds the seeds.
foreach(target csv catalog rules mesh vlm_answer orientation_cache model_metadata)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_csv PRIVATE opapack::core)
target_link_libraries(fuzz_catalog PRIVATE opapack::catalog)
target_link_libraries(fuzz_rules PRIVATE opapack::packing)
target_link_libraries(fuzz_mesh PRIVATE opapack::geometry)
target_link_libraries(fuzz_vlm_answer PRIVATE opapack::recognition)
target_link_libraries(fuzz_orientation_cache PRIVATE opapack::catalog)
# The model metadata reader and the configuration it parses are LibTorch-free sources of the
# learning module: compiled here alone, the fuzz build needs neither LibTorch nor its headers.
target_sources(fuzz_model_metadata PRIVATE ${PROJECT_SOURCE_DIR}/src/learning/model_metadata.cpp ${PROJECT_SOURCE_DIR}/src/learning/config.cpp)
target_include_directories(fuzz_model_metadata PRIVATE ${PROJECT_SOURCE_DIR}/src/learning ${PROJECT_SOURCE_DIR}/src/learning/include)
target_link_libraries(fuzz_model_metadata PRIVATE opapack::packing fmt::fmt)
