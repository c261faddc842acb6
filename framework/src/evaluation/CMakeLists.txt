target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/evaluation.cpp ${CMAKE_CURRENT_SOURCE_DIR}/runner.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/report.cpp)
