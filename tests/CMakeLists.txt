# One folder per area of the framework; each adds its own GoogleTest executables.
include(GoogleTest)
# poegrasp_add_test(NAME SOURCES a.cpp ... [LIBS x y]): a GoogleTest executable registered with ctest.
# Tests find ../shared through POEGRASP_SHARED_DIR and the test plugins through POEGRASP_TEST_PLUGIN_DIR.
get_filename_component(POEGRASP_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
function(poegrasp_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE poegrasp::core GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    POEGRASP_SHARED_DIR="${POEGRASP_SHARED_DIR}"
    POEGRASP_TEST_PLUGIN_DIR="${POEGRASP_TEST_PLUGIN_DIR}"
    POEGRASP_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()
file(GLOB _subdirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${_subdirs})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${d} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
