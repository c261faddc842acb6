target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io.cpp ${CMAKE_CURRENT_SOURCE_DIR}/mesh_ops.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ply_format.cpp)
