// Builds the PluginHost every command uses: directories from --plugin-path, then
// $POEGRASP_PLUGIN_PATH, then the build tree's plugin directory (docs/plugins.md).
#pragma once
#include "poegrasp/plugin/host.hpp"

namespace poegrasp::app {

/// The host for this invocation (from globalOptions().plugin_path and the environment).
/// InputError naming a missing directory.
PluginHost makePluginHost();

}  // namespace poegrasp::app
