# The project's Python scripts, run on synthetic inputs (no build products needed).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Scripts.UnionReports COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_union_reports.py)
  set_tests_properties(Scripts.UnionReports PROPERTIES TIMEOUT 60)
endif()
