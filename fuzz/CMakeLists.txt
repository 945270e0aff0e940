# libFuzzer targets (clang only; -DOPAPACK_FUZZ=ON, which also instruments the libraries with
# ASan and UBSan). scripts/fuzz.sh builds and runs them; fuzz/corpus/<target>/ holds the seeds.
foreach(target csv catalog rules mesh vlm_answer)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_csv PRIVATE opapack::core)
target_link_libraries(fuzz_catalog PRIVATE opapack::catalog)
target_link_libraries(fuzz_rules PRIVATE opapack::packing)
target_link_libraries(fuzz_mesh PRIVATE opapack::geometry)
target_link_libraries(fuzz_vlm_answer PRIVATE opapack::recognition)
