#pragma once
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "poegrasp/core/error.hpp"

namespace poegrasp::test {

/// A fresh temporary directory per test, removed when the test program exits.
inline std::string tempDir(const std::string& name) {
  struct Cleanup {
    std::vector<std::filesystem::path> dirs;
    ~Cleanup() {
      std::error_code ec;
      for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
    }
  };
  static Cleanup cleanup;
  const auto d = std::filesystem::temp_directory_path() / ("poegrasp_perception_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  cleanup.dirs.push_back(d);
  return d.string();
}

inline std::string sharedDir() { return POEGRASP_SHARED_DIR; }

/// Runs f, expects an InputError whose message contains every one of `parts`.
template <class F>
void expectInputError(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError containing '" << *parts.begin() << "'";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "message '" << msg << "' lacks '" << p << "'";
  }
}

}  // namespace poegrasp::test
