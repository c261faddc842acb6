find_package(Ceres REQUIRED)
poegrasp_add_plugin(ceres_refinement SOURCES ceres_refinement.cpp plugin.cpp ../local/local_refinement.cpp
  LIBS Ceres::ceres)
