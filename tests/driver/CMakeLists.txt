# The HandDriver helpers (core) and the MuJoCo driver (compiled in directly for its internals, and
# through the plugin host as a component).
poegrasp_add_test(test_simulation_object SOURCES test_simulation_object.cpp)
find_package(mujoco QUIET)  # imported targets are directory-scoped
if(TARGET mujoco_driver AND TARGET mujoco::mujoco)
  poegrasp_add_test(test_mujoco_driver SOURCES test_mujoco_driver.cpp ${PROJECT_SOURCE_DIR}/hands/mujoco_driver/mujoco_driver.cpp
                    LIBS mujoco::mujoco)
  target_include_directories(test_mujoco_driver PRIVATE ${PROJECT_SOURCE_DIR}/hands/mujoco_driver)
  add_dependencies(test_mujoco_driver mujoco_driver urdf_hand)
  target_compile_definitions(test_mujoco_driver PRIVATE POEGRASP_PLUGIN_DIR="${POEGRASP_PLUGIN_DIR}")
endif()
