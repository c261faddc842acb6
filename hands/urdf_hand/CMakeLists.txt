# The urdf_hand plugin: any hand given by a URDF file (the DLR-HIT II, the gripper, ...).
poegrasp_add_plugin(urdf_hand SOURCES plugin.cpp)
