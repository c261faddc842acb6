target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/convex.cpp)
