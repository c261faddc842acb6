// SIGINT/SIGTERM: the first sets a lock-free flag (the only thing a signal handler may safely do
// besides _exit), the second terminates immediately with 130.
#include "poegrasp/core/interrupt.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace poegrasp {
Interrupted::~Interrupted() = default;
}  // namespace poegrasp

namespace poegrasp::interrupt {
namespace {

std::atomic<bool> g_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void onSignal(int) {
  if (g_requested.exchange(true, std::memory_order_relaxed)) {
    // Second signal: the user insists. _exit is async-signal-safe; no destructors, no flushing,
    // and outputs are still whole because they are only ever renamed into place.
    _exit(130);
  }
  static const char msg[] = "\npoegrasp: interrupt: stopping at the next check point (again to quit now)\n";
  [[maybe_unused]] ssize_t n = write(STDERR_FILENO, msg, sizeof(msg) - 1);
}

}  // namespace

void install() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // blocking reads continue; the flag is polled at check points
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool requested() { return g_requested.load(std::memory_order_relaxed); }

void throwIfRequested() {
  if (requested()) throw Interrupted();
}

void request() { g_requested.store(true, std::memory_order_relaxed); }

void reset() { g_requested.store(false, std::memory_order_relaxed); }

}  // namespace poegrasp::interrupt
