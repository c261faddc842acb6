#include "plugin_host_cli.hpp"

#include "command.hpp"

namespace poegrasp::app {

PluginHost makePluginHost() {
  PluginSearchPath search;
  search.dirs = splitSearchPath(globalOptions().plugin_path);
  search.dirs_source = "given with --plugin-path";
  return PluginHost(search);
}

}  // namespace poegrasp::app
