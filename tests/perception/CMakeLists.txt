poegrasp_add_test(test_perception SOURCES test_mesh.cpp test_cloud_io.cpp test_camera.cpp test_features.cpp
  test_object_density.cpp)
