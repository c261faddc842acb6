# Planning end to end (Sec. 4). The experts and the optimiser are compiled in directly so that
# the tests exercise the same code as the plugins without going through the host.
set(_p ${PROJECT_SOURCE_DIR})
poegrasp_add_test(test_planning SOURCES test_normalisation.cpp test_transfer.cpp test_enclosure.cpp test_gradient.cpp test_seeding.cpp
  ${_p}/experts/contact/contact_expert.cpp ${_p}/experts/configuration/configuration_expert.cpp
  ${_p}/experts/collision/collision_expert.cpp ${_p}/experts/enclosure/enclosure_expert.cpp ${_p}/optimisers/simulated_annealing/simulated_annealing.cpp
  ${_p}/optimisers/nlopt_refinement/nlopt_refinement.cpp ${_p}/optimisers/local/local_refinement.cpp
  ${_p}/optimisers/ceres_refinement/ceres_refinement.cpp)
target_include_directories(test_planning PRIVATE ${_p})
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT2 REQUIRED IMPORTED_TARGET nlopt)
find_package(Ceres REQUIRED)
target_link_libraries(test_planning PRIVATE PkgConfig::NLOPT2 Ceres::ceres)
poegrasp_add_test(test_presets SOURCES test_presets.cpp)
poegrasp_add_test(test_optimisers SOURCES test_optimisers.cpp)
add_dependencies(test_optimisers poegrasp)
add_dependencies(test_presets poegrasp)
# The collision expert compiled in rounds as its plugin does (its clones: core/simd.hpp).
set_source_files_properties(${PROJECT_SOURCE_DIR}/experts/collision/collision_expert.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
