# Fast path == brute-force reference (issue 7). The experts and the annealer are plugins (MODULE
# libraries), so their sources are compiled into the test directly.
poegrasp_add_test(test_fast_paths SOURCES test_fast_paths.cpp
  ${PROJECT_SOURCE_DIR}/experts/contact/contact_expert.cpp
  ${PROJECT_SOURCE_DIR}/experts/configuration/configuration_expert.cpp
  ${PROJECT_SOURCE_DIR}/experts/collision/collision_expert.cpp
  ${PROJECT_SOURCE_DIR}/optimisers/simulated_annealing/simulated_annealing.cpp)
target_include_directories(test_fast_paths PRIVATE ${PROJECT_SOURCE_DIR})
# The collision expert compiled in rounds as its plugin does (its clones: core/simd.hpp).
set_source_files_properties(${PROJECT_SOURCE_DIR}/experts/collision/collision_expert.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
