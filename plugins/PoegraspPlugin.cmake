# poegrasp_add_plugin(NAME SOURCES a.cpp ... [LIBS x y] [TEST])
# Builds one plugin as a shared object (MODULE) linked against the core library, with the same
# compiler and flags as the host. Real plugins go to ${POEGRASP_PLUGIN_DIR}; TEST plugins go to
# ${POEGRASP_TEST_PLUGIN_DIR}, a directory the host never searches by default.
function(poegrasp_add_plugin name)
  cmake_parse_arguments(P "TEST" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} MODULE ${P_SOURCES})
  target_link_libraries(${name} PRIVATE poegrasp::core ${P_LIBS})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  if(P_TEST)
    set(_dir ${POEGRASP_TEST_PLUGIN_DIR})
  else()
    set(_dir ${POEGRASP_PLUGIN_DIR})
  endif()
  set_target_properties(${name} PROPERTIES PREFIX "libpoegrasp_" LIBRARY_OUTPUT_DIRECTORY ${_dir}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  # Plugins are built with the host; make sure `poegrasp` is never built without them.
  set_property(GLOBAL APPEND PROPERTY POEGRASP_PLUGIN_TARGETS ${name})
endfunction()
