// poegrasp: learn dexterous grasps from one demonstration and plan them on novel objects.
// Exit codes: 0 success, 2 bad input (one line naming what and where), 1 internal error,
// 130 interrupted (Ctrl-C or SIGTERM: the run stopped at a check point, outputs are whole).
#include <csignal>
#include <cstdio>
#include <exception>
#include <map>

#include "command.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/interrupt.hpp"
#include "poegrasp/core/log.hpp"

namespace poegrasp::app {

static std::map<std::string, CommandSetup>& registry() {
  static std::map<std::string, CommandSetup> r;
  return r;
}
bool registerCommand(const char* name, CommandSetup setup) {
  registry()[name] = std::move(setup);
  return true;
}
std::vector<std::pair<std::string, CommandSetup>> registeredCommands() {
  return {registry().begin(), registry().end()};
}
GlobalOptions& globalOptions() {
  static GlobalOptions g;
  return g;
}

}  // namespace poegrasp::app

int main(int argc, char** argv) {
  using namespace poegrasp;
  CLI::App root{"poegrasp " POEGRASP_VERSION
                ": one-shot learning and generation of dexterous grasps for novel objects\n"
                "(Kopicki et al., IJRR). Units: metres, radians; quaternions printed as w,x,y,z."};
  root.require_subcommand(1);
  auto& g = app::globalOptions();
  root.add_option("--plugin-path", g.plugin_path,
                  "Extra plugin directories, ':'-separated (also $POEGRASP_PLUGIN_PATH)");
  root.add_flag("-q,--quiet", g.quiet, "Only warnings and errors on stderr");
  root.add_flag("-v,--verbose", g.verbose, "Debug messages on stderr");
  root.set_version_flag("--version", POEGRASP_VERSION);
  root.parse_complete_callback([&] {
    log::setLevel(g.quiet ? log::Level::Warn : g.verbose ? log::Level::Debug : log::Level::Info);
  });
  for (auto& [name, setup] : app::registeredCommands()) setup(root);
  interrupt::install();
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = root.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const Interrupted&) {
    std::fprintf(stderr, "poegrasp: interrupted\n");
    return 130;
  } catch (const InputError& e) {
    std::fprintf(stderr, "poegrasp: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "poegrasp: internal error: %s\n", e.what());
    return 1;
  } catch (...) {
    // Not a std::exception (a plugin threw an int...): still an internal error, never a crash.
    std::fprintf(stderr, "poegrasp: internal error: unknown exception\n");
    return 1;
  }
  return 0;
}
