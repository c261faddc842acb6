poegrasp_add_plugin(contact_expert SOURCES contact_expert.cpp plugin.cpp)
