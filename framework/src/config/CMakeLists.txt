target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/params.cpp ${CMAKE_CURRENT_SOURCE_DIR}/graph.cpp)
