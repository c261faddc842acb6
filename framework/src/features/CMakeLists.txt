target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/spatial_index.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/surface_features.cpp ${CMAKE_CURRENT_SOURCE_DIR}/object_density.cpp)
