// Builds the PluginHost every command uses: directories from --plugin-path, then
// $POEGRASP_PLUGIN_PATH, then the build tree's plugin directory (docs/plugins.md).
#pragma once
#include <string>

#include "poegrasp/plugin/host.hpp"

namespace poegrasp::app {

/// The host for this invocation (from globalOptions().plugin_path and the environment).
/// InputError naming a missing directory.
PluginHost makePluginHost();

/// Checks, before a long run, that `path` can be written: its directory exists and accepts a new
/// file (a probe is created and removed). InputError naming the path and the directory otherwise,
/// so that a plan does not run for minutes and then fail to save.
void checkOutputWritable(const std::string& path);

}  // namespace poegrasp::app
