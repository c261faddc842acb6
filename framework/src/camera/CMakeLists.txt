target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/raycaster.cpp ${CMAKE_CURRENT_SOURCE_DIR}/depth_camera.cpp)
