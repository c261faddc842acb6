// `poegrasp plugins [--json]`: every plugin component on the search path (id, kind, library,
// description), and every library that cannot be used with the reason (e.g. an ABI mismatch).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "plugin_host_cli.hpp"

namespace poegrasp::app {

static void runPlugins(bool json) {
  const PluginHost host = makePluginHost();
  const auto list = host.list();
  if (json) {
    nlohmann::json out;
    out["search_path"] = host.searchPath();
    out["components"] = nlohmann::json::array();
    out["problems"] = nlohmann::json::array();
    for (auto& c : list) {
      if (c.ok()) {
        out["components"].push_back(
            {{"id", c.id}, {"kind", toString(c.kind)}, {"library", c.library}, {"description", c.description}});
      } else {
        out["problems"].push_back({{"id", c.id}, {"library", c.library}, {"problem", c.problem}});
      }
    }
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::size_t wid = 2, wkind = 4;
  for (auto& c : list)
    if (c.ok()) wid = std::max(wid, c.id.size()), wkind = std::max(wkind, std::string(toString(c.kind)).size());
  std::printf("%-*s  %-*s  %s\n", static_cast<int>(wid), "ID", static_cast<int>(wkind), "KIND", "DESCRIPTION / LIBRARY");
  std::size_t n = 0;
  for (auto& c : list) {
    if (!c.ok()) continue;
    ++n;
    std::printf("%-*s  %-*s  %s\n%-*s  %-*s  %s\n", static_cast<int>(wid), c.id.c_str(), static_cast<int>(wkind),
                toString(c.kind), c.description.c_str(), static_cast<int>(wid), "", static_cast<int>(wkind), "",
                c.library.c_str());
  }
  if (n == 0) std::printf("(no plugin components found)\n");
  std::string dirs;
  for (auto& d : host.searchPath()) dirs += (dirs.empty() ? "" : ":") + d;
  std::printf("\nsearch path: %s\n", dirs.empty() ? "(empty)" : dirs.c_str());
  // Unusable libraries go to stderr, so that stdout stays a clean table.
  std::vector<std::string> seen;
  for (auto& c : list) {
    if (c.ok() || std::find(seen.begin(), seen.end(), c.problem) != seen.end()) continue;
    seen.push_back(c.problem);
    std::fprintf(stderr, "warning: unusable plugin library: %s\n", c.problem.c_str());
  }
}

static void setupPlugins(CLI::App& root) {
  auto* c = root.add_subcommand("plugins", "List the plugin components found on the search path");
  auto json = std::make_shared<bool>(false);
  c->add_flag("--json", *json, "Print JSON instead of a table");
  c->callback([json] { runPlugins(*json); });
}
POEGRASP_COMMAND(setupPlugins);

}  // namespace poegrasp::app
