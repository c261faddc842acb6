// PLY cloud reader (ascii, binary_little_endian).
#include "fuzz_util.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
POEGRASP_FUZZ_QUIET_INIT
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return poegrasp::fuzz::readAsFile(data, size, "ply", [](const std::string& p) { poegrasp::loadPly(p); });
}
