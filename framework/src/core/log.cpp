#include "poegrasp/core/log.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <mutex>

namespace poegrasp::log {
namespace {
std::atomic<Level> g_level{Level::Info};
std::mutex g_mutex;
}  // namespace

void setLevel(Level l) { g_level = l; }
Level level() { return g_level; }

static void emit(Level l, const char* tag, const std::string& m) {
  if (static_cast<int>(g_level.load()) < static_cast<int>(l)) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "%s%s\n", tag, m.c_str());
}
void warn(const std::string& m) { emit(Level::Warn, "warning: ", m); }
void info(const std::string& m) { emit(Level::Info, "", m); }
void debug(const std::string& m) { emit(Level::Debug, "debug: ", m); }

void progress(const std::string& label, std::size_t done, std::size_t total) {
  if (static_cast<int>(g_level.load()) < static_cast<int>(Level::Info)) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  static const bool tty = ::isatty(2);
  if (tty) {
    std::fprintf(stderr, "\r%s: %zu/%zu%s", label.c_str(), done, total, done >= total ? "\n" : "");
  } else if (done >= total || done == 0) {
    std::fprintf(stderr, "%s: %zu/%zu\n", label.c_str(), done, total);
  }
}

}  // namespace poegrasp::log
