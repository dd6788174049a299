# Pipeline parsing fuzz target. -DMIMIC_FUZZ=ON with clang builds the libFuzzer binary
# (run: build-fuzz/bin/fuzz_pipeline -max_total_time=300 tests/runtime/pipelines/bad); every build
# replays the malformed-pipeline corpus and all its prefixes through the same entry point.
if(MIMIC_FUZZ)
  add_executable(fuzz_pipeline fuzz_pipeline.cpp)
  target_link_options(fuzz_pipeline PRIVATE -fsanitize=fuzzer)
else()
  add_executable(fuzz_pipeline fuzz_pipeline.cpp replay_main.cpp)
  file(GLOB corpus ${CMAKE_SOURCE_DIR}/tests/runtime/pipelines/*/*.yaml)
  add_test(NAME fuzz_pipeline_replay COMMAND fuzz_pipeline ${corpus})
endif()
target_link_libraries(fuzz_pipeline PRIVATE mimic)
add_dependencies(fuzz_pipeline mimic_test_plugins)
target_compile_definitions(fuzz_pipeline PRIVATE
  MIMIC_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test-plugins")
