// Learned model file reader (JSON).
#include "fuzz_util.hpp"
#include "poegrasp/learning/grasp_model.hpp"
POEGRASP_FUZZ_QUIET_INIT
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return poegrasp::fuzz::readAsFile(data, size, "json", [](const std::string& p) { poegrasp::loadModel(p); });
}
