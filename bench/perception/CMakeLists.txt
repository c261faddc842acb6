# poegrasp_bench_perception: timing of surface features on a 7-view scan of the YCB mug and the
# surface coverage of 1 vs 7 views. Not run by ctest.
add_executable(poegrasp_bench_perception bench_perception.cpp)
target_link_libraries(poegrasp_bench_perception PRIVATE poegrasp::core)
get_filename_component(_shared ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
target_compile_definitions(poegrasp_bench_perception PRIVATE POEGRASP_SHARED_DIR="${_shared}")
