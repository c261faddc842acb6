// The subcommand registry of the `poegrasp` tool. A command file defines
//   static void setupFoo(CLI::App& root) { auto* c = root.add_subcommand("foo", "...");
//                                          c->callback([=] { ... }); }
//   POEGRASP_COMMAND(setupFoo);
// Callbacks throw poegrasp::InputError for bad input (exit 2) and anything else for an internal
// error (exit 1); main() turns them into one line on stderr.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace poegrasp::app {

using CommandSetup = std::function<void(CLI::App& root)>;

/// Registers a subcommand set-up function; called from static initialisers (POEGRASP_COMMAND).
bool registerCommand(const char* name, CommandSetup setup);

/// All registered set-up functions, in name order (so --help is stable).
std::vector<std::pair<std::string, CommandSetup>> registeredCommands();

/// Options every command shares (set by main before the callback runs).
struct GlobalOptions {
  std::string plugin_path;  ///< extra plugin directories, ':'-separated (also $POEGRASP_PLUGIN_PATH)
  bool quiet = false;
  bool verbose = false;
};
GlobalOptions& globalOptions();

}  // namespace poegrasp::app

#define POEGRASP_COMMAND(fn) \
  static const bool poegrasp_command_registered_##fn = ::poegrasp::app::registerCommand(#fn, fn)
