// OBJ mesh reader, whole mesh and per-piece (the collision.obj format).
#include "fuzz_util.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"
POEGRASP_FUZZ_QUIET_INIT
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return poegrasp::fuzz::readAsFile(data, size, "obj", [](const std::string& p) {
    try {
      poegrasp::readObj(p);
    } catch (const poegrasp::InputError&) {
    }
    std::vector<std::string> names;
    poegrasp::readObjPieces(p, &names);
  });
}
