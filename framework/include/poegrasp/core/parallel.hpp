// Blocks of [0, n) claimed in order by the caller and a process-wide pool of worker threads
// (started on first use, kept for the process). Callers write each item's result to its own
// slot, so results never depend on the thread count or on timing.
#pragma once
#include <cstddef>
#include <functional>

namespace poegrasp {

/// Runs f(begin, end) over [0, n) in blocks of `block` items (the last may be shorter) on up to
/// `threads` threads, the caller's included. The first exception thrown by f is rethrown after
/// every worker has stopped; the others stop at their next claim.
void parallelBlocks(std::size_t threads, std::size_t n, std::size_t block,
                    const std::function<void(std::size_t, std::size_t)>& f);

}  // namespace poegrasp
