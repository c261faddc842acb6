if(benchmark_FOUND)
  file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(_bench_sources)
    # The collision expert is a plugin (a MODULE library): its source is compiled in, as the
    # fast-path tests do.
    add_executable(poegrasp_micro_bench ${_bench_sources} ${PROJECT_SOURCE_DIR}/experts/collision/collision_expert.cpp)
    target_include_directories(poegrasp_micro_bench PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(poegrasp_micro_bench PRIVATE poegrasp::core benchmark::benchmark benchmark::benchmark_main)
  endif()
endif()
# The collision expert compiled in rounds as its plugin does (its clones: core/simd.hpp).
set_source_files_properties(${PROJECT_SOURCE_DIR}/experts/collision/collision_expert.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
