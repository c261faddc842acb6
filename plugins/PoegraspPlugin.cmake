# poegrasp_add_plugin(NAME SOURCES a.cpp ... [LIBS x y] [TEST])
# Builds one plugin as a shared object (MODULE) linked against the core library, with the same
# compiler and flags as the host (the ABI stamp of docs/plugins.md checks that they agree).
# The output is libpoegrasp_<NAME>.so: the host only looks at files named libpoegrasp_*.so.
# Real plugins go to ${POEGRASP_PLUGIN_DIR}; TEST plugins go to ${POEGRASP_TEST_PLUGIN_DIR}, a
# directory the host never searches by default.
function(poegrasp_add_plugin name)
  cmake_parse_arguments(P "TEST" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} MODULE ${P_SOURCES})
  # Boost::headers for boost/dll/alias.hpp (the export macro); header-only, nothing to link.
  target_link_libraries(${name} PRIVATE poegrasp::core Boost::headers ${P_LIBS})
  target_compile_options(${name} PRIVATE -Wall -Wextra ${POEGRASP_VECTOR_FLAGS})
  if(P_TEST)
    set(_dir ${POEGRASP_TEST_PLUGIN_DIR})
  else()
    set(_dir ${POEGRASP_PLUGIN_DIR})
  endif()
  # Hidden visibility: only the "poegrasp" section aliases (ABI stamp, component descriptors) are
  # exported, so two plugins never bind to each other's symbols.
  set_target_properties(${name} PROPERTIES PREFIX "libpoegrasp_" SUFFIX ".so" LIBRARY_OUTPUT_DIRECTORY ${_dir}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(NOT P_TEST)
    # Plugins are built with the host; make sure `poegrasp` is never built without them.
    set_property(GLOBAL APPEND PROPERTY POEGRASP_PLUGIN_TARGETS ${name})
  endif()
endfunction()
