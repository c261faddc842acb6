// parallelBlocks (core/parallel.hpp): every item exactly once, whatever the thread count; the
// first exception reaches the caller; nested calls and concurrent callers complete (the pool's
// caller-works rule: no call waits on a helper that never starts).
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "poegrasp/core/parallel.hpp"

using poegrasp::parallelBlocks;

TEST(ParallelBlocks, EveryItemOnceForAnyThreadCount) {
  for (std::size_t threads : {1u, 2u, 3u, 8u}) {
    for (std::size_t n : {0u, 1u, 7u, 1000u}) {
      std::vector<int> hits(n, 0);
      parallelBlocks(threads, n, 3, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) ++hits[i];
      });
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i], 1) << "threads " << threads << ", n " << n << ", item " << i;
    }
  }
}

TEST(ParallelBlocks, FirstExceptionReachesTheCaller) {
  std::atomic<int> calls{0};
  EXPECT_THROW(parallelBlocks(4, 10000, 1,
                              [&](std::size_t b, std::size_t) {
                                ++calls;
                                if (b == 17) throw std::runtime_error("block 17");
                              }),
               std::runtime_error);
  EXPECT_GE(calls.load(), 1);  // how many ran before the others stopped depends on timing
  // The pool is still usable afterwards.
  std::atomic<std::size_t> sum{0};
  parallelBlocks(4, 100, 1, [&](std::size_t b, std::size_t) { sum += b; });
  EXPECT_EQ(sum.load(), 4950u);
}

TEST(ParallelBlocks, NestedAndConcurrentCallsComplete) {
  std::atomic<std::size_t> total{0};
  auto nested = [&] {
    parallelBlocks(3, 20, 1, [&](std::size_t, std::size_t) {
      parallelBlocks(3, 50, 5, [&](std::size_t b, std::size_t e) { total += e - b; });
    });
  };
  std::thread a(nested), b(nested);
  nested();
  a.join();
  b.join();
  EXPECT_EQ(total.load(), 3u * 20u * 50u);
}
