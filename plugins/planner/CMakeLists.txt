poegrasp_add_plugin(grasp_planner SOURCES plugin.cpp)
