# libFuzzer targets (scripts/fuzz.sh builds and runs them; docs/robustness.md).
foreach(target read_mesh_fuzzer pipeline_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE meshemd::meshemd meshemd_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
