# The config-parser fuzzers: libFuzzer supplies main() and drives LLVMFuzzerTestOneInput.
# tests/fuzz/run.sh configures a build with HROM_FUZZ=ON, builds these and runs them.
foreach(target fuzz_config fuzz_overrides)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE hrom::hrom hrom_warnings)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
