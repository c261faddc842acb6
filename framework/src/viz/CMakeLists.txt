# Headless pictures (software rasteriser, PNG via zlib) and the viewer's scene data.
find_package(ZLIB REQUIRED)
target_sources(poegrasp_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/image.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/raster.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene_render.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plots.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/viewer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene_input.cpp)
target_link_libraries(poegrasp_core PRIVATE ZLIB::ZLIB)
