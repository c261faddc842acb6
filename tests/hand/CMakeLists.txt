poegrasp_add_test(test_hand SOURCES test_urdf_hand.cpp test_urdf_errors.cpp)
# The urdf_hand plugin through the plugin host and the config graph (hand.yaml files).
if(TARGET urdf_hand)
  poegrasp_add_test(test_hand_plugin SOURCES test_hand_plugin.cpp)
  add_dependencies(test_hand_plugin urdf_hand)
  target_compile_definitions(test_hand_plugin PRIVATE POEGRASP_PLUGIN_DIR="${POEGRASP_PLUGIN_DIR}")
endif()
