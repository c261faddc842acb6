# The MuJoCo hand driver (docs/simulation.md): executes planned grasps in physics.
find_package(mujoco QUIET)
if(mujoco_FOUND)
  poegrasp_add_plugin(mujoco_driver SOURCES plugin.cpp mujoco_driver.cpp LIBS mujoco::mujoco)
else()
  message(STATUS "MuJoCo not found: the mujoco_driver plugin is not built")
endif()
