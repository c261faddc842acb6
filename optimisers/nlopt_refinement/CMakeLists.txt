find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
poegrasp_add_plugin(nlopt_refinement SOURCES nlopt_refinement.cpp plugin.cpp ../local/local_refinement.cpp
  LIBS PkgConfig::NLOPT)
