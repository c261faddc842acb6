target_sources(poegrasp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/abi.cpp ${CMAKE_CURRENT_SOURCE_DIR}/host.cpp)
