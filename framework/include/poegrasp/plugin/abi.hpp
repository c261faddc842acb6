// The ABI stamp: what a plugin library and the host must agree on before the host calls any of the
// plugin's code (docs/plugins.md). Mixed Eigen alignment or a different API between libraries
// corrupts memory silently, so a mismatch is refused with both stamps in the message.
//
// The stamp is a plain C-layout struct (fixed-size char arrays and ints, a magic number and its own
// size first), exported through an extern "C" symbol, so reading it is safe even from a plugin built
// against a different version of this header.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>

/// Bumped whenever an interface header, Params/ParamSchema/BuildContext or the export macro changes
/// in a way that breaks binary compatibility with already built plugins.
#define POEGRASP_PLUGIN_API_VERSION 8

#if defined(__clang__)
#define POEGRASP_ABI_COMPILER "clang " __clang_version__
#elif defined(__GNUC__)
#define POEGRASP_ABI_COMPILER "gcc " __VERSION__
#else
#define POEGRASP_ABI_COMPILER "unknown"
#endif

#ifdef NDEBUG
#define POEGRASP_ABI_DEBUG 0
#else
#define POEGRASP_ABI_DEBUG 1
#endif

// Test hook: the deliberately mismatched test plugin is compiled with this define (tests/plugin).
#ifdef POEGRASP_ABI_STAMP_TEST_API_VERSION
#define POEGRASP_ABI_STAMP_API_VERSION POEGRASP_ABI_STAMP_TEST_API_VERSION
#else
#define POEGRASP_ABI_STAMP_API_VERSION POEGRASP_PLUGIN_API_VERSION
#endif

/// 'PGAB': identifies the struct before any other field is trusted.
#define POEGRASP_ABI_MAGIC 0x50474142u

extern "C" {
/// Layout is frozen: fields may only be appended (struct_size tells the reader what is there).
struct PoegraspAbiStamp {
  std::uint32_t magic;        ///< POEGRASP_ABI_MAGIC
  std::uint32_t struct_size;  ///< sizeof(PoegraspAbiStamp) in the library that made it
  std::int32_t api_version;   ///< POEGRASP_PLUGIN_API_VERSION
  char compiler[64];          ///< "gcc 12.2.0", NUL-terminated
  std::int32_t eigen_world, eigen_major, eigen_minor;
  std::int32_t eigen_max_align_bytes;         ///< EIGEN_MAX_ALIGN_BYTES
  std::int32_t eigen_max_static_align_bytes;  ///< EIGEN_MAX_STATIC_ALIGN_BYTES
  std::int32_t debug;                         ///< 1 if built without NDEBUG
};
}

/// Aggregate initialiser of the stamp for the translation unit it is expanded in.
#define POEGRASP_ABI_STAMP_INIT                                                                   \
  {POEGRASP_ABI_MAGIC, static_cast<std::uint32_t>(sizeof(PoegraspAbiStamp)),                   \
   POEGRASP_ABI_STAMP_API_VERSION, POEGRASP_ABI_COMPILER, EIGEN_WORLD_VERSION,                 \
   EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, EIGEN_MAX_ALIGN_BYTES,                            \
   EIGEN_MAX_STATIC_ALIGN_BYTES, POEGRASP_ABI_DEBUG}

namespace poegrasp::plugin {

/// The stamp the host (libpoegrasp_core) was built with.
const PoegraspAbiStamp& hostAbiStamp();

/// "API 1, gcc 12.2.0, Eigen 3.4.0 align 16/16, release".
std::string describe(const PoegraspAbiStamp& stamp);

/// True if a plugin with stamp `plugin` may be used by a host with stamp `host`: every field equal.
bool compatible(const PoegraspAbiStamp& host, const PoegraspAbiStamp& plugin);

}  // namespace poegrasp::plugin
