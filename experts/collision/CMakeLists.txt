poegrasp_add_plugin(collision_expert SOURCES collision_expert.cpp plugin.cpp)
