// Grasps file reader (JSON, what `poegrasp plan` writes).
#include "fuzz_util.hpp"
#include "poegrasp/inference/grasp_io.hpp"
POEGRASP_FUZZ_QUIET_INIT
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return poegrasp::fuzz::readAsFile(data, size, "json", [](const std::string& p) { poegrasp::loadGrasps(p); });
}
