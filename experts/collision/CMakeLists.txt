poegrasp_add_plugin(collision_expert SOURCES collision_expert.cpp plugin.cpp)
target_compile_options(collision_expert PRIVATE -ffp-contract=off)  # the clones of depthInPiece round alike (core/simd.hpp)
