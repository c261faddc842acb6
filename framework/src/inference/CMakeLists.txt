target_sources(poegrasp_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/query_density.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/objective.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/planner.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/grasp_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plan_session.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/approach.cpp)
