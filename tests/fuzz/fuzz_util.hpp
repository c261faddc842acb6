// Shared helpers of the libFuzzer targets: every reader takes a path, so the input is written to a
// per-process temporary file with the extension the reader dispatches on. A reader may throw
// poegrasp::InputError (bad input, reported to the user); anything else escaping it, a crash, a
// sanitizer report, a leak or a hang is a finding.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/log.hpp"

namespace poegrasp::fuzz {

inline std::string tempPath(const std::string& ext) {
  const char* dir = std::getenv("TMPDIR");
  std::string d = dir ? dir : (access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
  return d + "/poegrasp_fuzz_" + std::to_string(getpid()) + "." + ext;
}

inline void writeInput(const std::string& path, const std::uint8_t* data, std::size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

/// Runs `read(path)` on the input stored under a temporary path ending in `ext`.
template <class F>
int readAsFile(const std::uint8_t* data, std::size_t size, const std::string& ext, F&& read) {
  static const std::string path = tempPath(ext);
  writeInput(path, data, size);
  try {
    read(path);
  } catch (const poegrasp::InputError&) {
    // expected for malformed input
  }
  return 0;
}

inline void quietLogs() { log::setLevel(log::Level::Quiet); }

}  // namespace poegrasp::fuzz

#define POEGRASP_FUZZ_QUIET_INIT                                   \
  extern "C" int LLVMFuzzerInitialize(int*, char***) {             \
    poegrasp::fuzz::quietLogs();                                   \
    return 0;                                                      \
  }
