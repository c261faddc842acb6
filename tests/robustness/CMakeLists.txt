# Robustness: bad inputs and faults at the library level and through the `poegrasp` binary, and
# every fuzzing finding kept as a regression test (docs/robustness.md).
poegrasp_add_test(test_robustness
  SOURCES robust_util.cpp test_inputs.cpp test_cli.cpp test_fuzz_regressions.cpp
  LIBS GTest::gmock nlohmann_json::nlohmann_json)
target_compile_definitions(test_robustness PRIVATE POEGRASP_CLI="$<TARGET_FILE:poegrasp>"
  POEGRASP_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus"
  POEGRASP_REGRESSION_DIR="${CMAKE_CURRENT_SOURCE_DIR}/inputs")
add_dependencies(test_robustness poegrasp testplug_good testplug_throwing)
