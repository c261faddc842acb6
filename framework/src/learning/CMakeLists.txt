target_sources(poegrasp_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/contact_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/configuration_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/grasp_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/demonstration.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/teach.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/learner.cpp)
