target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/hand_driver.cpp ${CMAKE_CURRENT_SOURCE_DIR}/simulation_object.cpp)
