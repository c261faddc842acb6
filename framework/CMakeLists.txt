# The core library: math, interfaces, plugin host, config graph, hand kinematics, perception,
# learning and inference. Each area lists its own sources in src/<area>/CMakeLists.txt.
add_library(poegrasp_core SHARED)
add_library(poegrasp::core ALIAS poegrasp_core)
target_include_directories(poegrasp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(poegrasp_core PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json Boost::filesystem ${CMAKE_DL_LIBS})
# -ffp-contract=off: the instruction-set clones of the hot loops (core/simd.hpp) must round like
# the baseline build, which has no fused multiply-add. POEGRASP_VECTOR_FLAGS (the top-level
# CMakeLists.txt) let those loops vectorise without AVX-512.
target_compile_options(poegrasp_core PRIVATE -Wall -Wextra -ffp-contract=off ${POEGRASP_VECTOR_FLAGS})
target_compile_definitions(poegrasp_core PUBLIC
  POEGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  POEGRASP_DEFAULT_PLUGIN_DIR="${POEGRASP_PLUGIN_DIR}"
  POEGRASP_VERSION="${PROJECT_VERSION}")

file(GLOB _areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
foreach(area ${_areas})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/CMakeLists.txt)
    add_subdirectory(src/${area})
  endif()
endforeach()
