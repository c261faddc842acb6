# PCL is confined to pcd_io.cpp (slow headers; no PCL type crosses our interfaces), linked privately.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/pcd_io.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cloud_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cloud_checks.cpp)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/pcd_io.cpp PROPERTIES
  INCLUDE_DIRECTORIES "${PCL_INCLUDE_DIRS}")
target_link_libraries(poegrasp_core PRIVATE ${PCL_LIBRARIES})
