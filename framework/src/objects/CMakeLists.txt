target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/procedural.cpp ${CMAKE_CURRENT_SOURCE_DIR}/object_dir.cpp)
