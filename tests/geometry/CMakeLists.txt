# FCL is the independent reference for the distances (tests only: no FCL in the library).
find_package(fcl QUIET)
if(fcl_FOUND)
  poegrasp_add_test(test_geometry SOURCES test_convex.cpp LIBS fcl)
  target_compile_definitions(test_geometry PRIVATE POEGRASP_HAVE_FCL=1)
else()
  poegrasp_add_test(test_geometry SOURCES test_convex.cpp)
endif()
