poegrasp_add_plugin(selection SOURCES selection.cpp plugin.cpp)
