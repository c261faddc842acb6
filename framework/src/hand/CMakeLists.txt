target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/hand.cpp ${CMAKE_CURRENT_SOURCE_DIR}/urdf_hand.cpp)
# urdfdom's parser header includes TinyXML; we also read the document order of <joint> with it.
target_link_libraries(poegrasp_core PRIVATE PkgConfig::URDFDOM tinyxml)
