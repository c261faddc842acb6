// Demonstration reader (YAML; JSON goes through the same YAML parser).
#include "fuzz_util.hpp"
#include "poegrasp/learning/demonstration.hpp"
POEGRASP_FUZZ_QUIET_INIT
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return poegrasp::fuzz::readAsFile(data, size, "yaml", [](const std::string& p) { poegrasp::loadDemonstration(p, 0); });
}
