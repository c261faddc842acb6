// parallelFor over [0, n) in contiguous chunks (internal). Work items must not depend on which
// thread runs them: every random draw comes from a stream keyed by the item index.
#pragma once
#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace poegrasp::detail {

template <class F>  // F(std::size_t begin, std::size_t end)
void parallelChunks(std::size_t n, int threads, F&& f) {
  unsigned t = threads > 0 ? static_cast<unsigned>(threads) : std::max(1u, std::thread::hardware_concurrency());
  t = static_cast<unsigned>(std::min<std::size_t>(t, std::max<std::size_t>(1, n / 256)));
  if (t <= 1) {
    f(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(t);
  const std::size_t chunk = (n + t - 1) / t;
  for (unsigned k = 0; k < t; ++k)
    pool.emplace_back([&, k] {
      try {
        f(std::min(n, k * chunk), std::min(n, (k + 1) * chunk));
      } catch (...) {
        errors[k] = std::current_exception();
      }
    });
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace poegrasp::detail
