#include "poegrasp/plugin/abi.hpp"

#include <cstring>

namespace poegrasp::plugin {

const PoegraspAbiStamp& hostAbiStamp() {
  // Compiled into libpoegrasp_core with the flags every plugin must share.
  static const PoegraspAbiStamp stamp = {POEGRASP_ABI_MAGIC, static_cast<std::uint32_t>(sizeof(PoegraspAbiStamp)),
                                         POEGRASP_PLUGIN_API_VERSION, POEGRASP_ABI_COMPILER, EIGEN_WORLD_VERSION,
                                         EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, EIGEN_MAX_ALIGN_BYTES,
                                         EIGEN_MAX_STATIC_ALIGN_BYTES, POEGRASP_ABI_DEBUG};
  return stamp;
}

std::string describe(const PoegraspAbiStamp& s) {
  const std::string compiler(s.compiler, strnlen(s.compiler, sizeof s.compiler));
  return "API " + std::to_string(s.api_version) + ", " + compiler + ", Eigen " + std::to_string(s.eigen_world) + "." +
         std::to_string(s.eigen_major) + "." + std::to_string(s.eigen_minor) + " align " +
         std::to_string(s.eigen_max_align_bytes) + "/" + std::to_string(s.eigen_max_static_align_bytes) + ", " +
         (s.debug ? "debug" : "release");
}

bool compatible(const PoegraspAbiStamp& h, const PoegraspAbiStamp& p) {
  return h.magic == p.magic && h.struct_size == p.struct_size && h.api_version == p.api_version &&
         strncmp(h.compiler, p.compiler, sizeof h.compiler) == 0 && h.eigen_world == p.eigen_world &&
         h.eigen_major == p.eigen_major && h.eigen_minor == p.eigen_minor &&
         h.eigen_max_align_bytes == p.eigen_max_align_bytes &&
         h.eigen_max_static_align_bytes == p.eigen_max_static_align_bytes && h.debug == p.debug;
}

}  // namespace poegrasp::plugin
