poegrasp_add_plugin(enclosure_expert SOURCES enclosure_expert.cpp plugin.cpp)
