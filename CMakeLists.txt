# poegrasp: one-shot learning and generation of dexterous grasps (Kopicki et al., IJRR).
# One build makes the core library, every plugin (one shared object each) and the `poegrasp` CLI.
cmake_minimum_required(VERSION 3.22)
# C is needed: Debian's PCL config pulls VTK, whose VTK::mpi target needs MPI::MPI_C.
project(poegrasp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# No -march=native anywhere: host and plugins must agree on Eigen's alignment (docs/design.md).
# -fno-trapping-math for the core and the plugins: the hot loops' selects (a clamp, a term
# kept or not) may then be computed on both sides, so GCC vectorises them in the AVX2 and SSE2
# clones too (core/simd.hpp); with trapping math it did so only with AVX-512's masks. It changes
# no value (IEEE rounding, no reassociation, no contraction); poegrasp never reads or traps on
# the floating-point exception flags.
set(POEGRASP_VECTOR_FLAGS -fno-trapping-math)

option(POEGRASP_BUILD_TESTS "Build the test suite" ON)
option(POEGRASP_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(POEGRASP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(POEGRASP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# Real plugins land here; the host searches it by default.
set(POEGRASP_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)
# Test plugins land apart so that they are never listed as real ones.
set(POEGRASP_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem system)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

include(plugins/PoegraspPlugin.cmake)

add_subdirectory(framework)
add_subdirectory(plugins)
add_subdirectory(hands)
add_subdirectory(experts)
add_subdirectory(optimisers)
add_subdirectory(apps)

if(POEGRASP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(POEGRASP_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  add_subdirectory(bench)
endif()
