# libFuzzer targets, one per reader (docs/robustness.md). Built only with -DPOEGRASP_FUZZ=ON and
# clang (scripts/fuzz configures build-fuzz that way, with POEGRASP_SANITIZE=ON so every target
# also runs under AddressSanitizer + UndefinedBehaviorSanitizer).
option(POEGRASP_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(NOT POEGRASP_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "POEGRASP_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "-DCMAKE_C_COMPILER=clang (scripts/install-fuzz-deps installs it)")
endif()
# Coverage feedback for the code under test; the fuzz executables link libFuzzer's main.
target_compile_options(poegrasp_core PRIVATE -fsanitize=fuzzer-no-link)
set(POEGRASP_FUZZ_TARGETS pcd ply_cloud stl obj ply_mesh urdf config demonstration model grasps)
add_custom_target(poegrasp_fuzzers)
foreach(t ${POEGRASP_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE poegrasp::core)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE POEGRASP_TEST_PLUGIN_DIR="${POEGRASP_TEST_PLUGIN_DIR}")
  add_dependencies(poegrasp_fuzzers fuzz_${t})
endforeach()
add_dependencies(fuzz_config testplug_good)
