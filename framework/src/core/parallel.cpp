#include "poegrasp/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace poegrasp {

void parallelBlocks(std::size_t threads, std::size_t n, std::size_t block,
                    const std::function<void(std::size_t, std::size_t)>& f) {
  block = std::max<std::size_t>(1, block);
  threads = std::min(threads, (n + block - 1) / block);
  if (threads <= 1) {
    if (n > 0) f(0, n);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (;;) {
      const std::size_t b = next.fetch_add(block);
      if (b >= n) return;
      try {
        f(b, std::min(n, b + block));
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;  // the others stop at their next claim
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace poegrasp
