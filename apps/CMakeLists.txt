# The `poegrasp` command-line tool. Every subcommand lives in its own cmd_*.cpp and registers
# itself (POEGRASP_COMMAND), so adding a command touches no other file.
file(GLOB POEGRASP_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/poegrasp/*.cpp)
add_executable(poegrasp ${POEGRASP_CMD_SOURCES})
target_link_libraries(poegrasp PRIVATE poegrasp::core CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
target_compile_options(poegrasp PRIVATE -Wall -Wextra)
get_property(_plugins GLOBAL PROPERTY POEGRASP_PLUGIN_TARGETS)
if(_plugins)
  add_dependencies(poegrasp ${_plugins})
endif()
