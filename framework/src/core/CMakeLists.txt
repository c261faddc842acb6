target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/error.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io.cpp ${CMAKE_CURRENT_SOURCE_DIR}/log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.cpp ${CMAKE_CURRENT_SOURCE_DIR}/parallel.cpp)
