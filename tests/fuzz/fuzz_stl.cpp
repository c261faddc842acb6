// STL mesh reader (binary and ASCII).
#include "fuzz_util.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"
POEGRASP_FUZZ_QUIET_INIT
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return poegrasp::fuzz::readAsFile(data, size, "stl", [](const std::string& p) { poegrasp::readStl(p); });
}
