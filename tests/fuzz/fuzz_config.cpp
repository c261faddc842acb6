// Config graph YAML (ComponentGraph::loadString) against the test plugins of tests/plugin, which
// have parameters of every kind (double with range and unit, int, string, path, references).
#include "fuzz_util.hpp"
#include "poegrasp/config/graph.hpp"
#include "poegrasp/plugin/host.hpp"
POEGRASP_FUZZ_QUIET_INIT
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const poegrasp::PluginHost host(poegrasp::PluginSearchPath{{POEGRASP_TEST_PLUGIN_DIR}, false, false});
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  try {
    const auto g = poegrasp::ComponentGraph::loadString(yaml, "fuzz.yaml", host, {}, "/cfg");
    for (const auto& name : g.names()) g.params(name);
  } catch (const poegrasp::InputError&) {
  }
  return 0;
}
