#include "poegrasp/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace poegrasp {
namespace {

// One call's shared state. Helpers hold it by shared_ptr: a helper that starts after the caller
// has finished finds it closed and returns without touching f (which lives in the caller's frame).
struct Job {
  const std::function<void(std::size_t, std::size_t)>* f = nullptr;
  std::size_t n = 0, block = 1;
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::condition_variable done;
  bool closed = false;
  int running = 0;  // helpers inside work()
  std::exception_ptr error;

  void work() {
    for (;;) {
      const std::size_t b = next.fetch_add(block);
      if (b >= n) return;
      try {
        (*f)(b, std::min(n, b + block));
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        next = n;  // the others stop at their next claim
        return;
      }
    }
  }
  void help() {
    {
      std::lock_guard<std::mutex> lock(m);
      if (closed) return;
      ++running;
    }
    work();
    std::lock_guard<std::mutex> lock(m);
    if (--running == 0) done.notify_all();
  }
};

// A process-wide pool of worker threads, started on first use and grown to the largest number
// of helpers asked for. An annealing run makes ~1,500 parallel calls of a few milliseconds each;
// starting threads per call cost a measurable share of them (docs/performance.md, Update 5).
// Workers are detached daemons that wait on a queue; they never run user code outside a call
// that is waiting for them.
class Pool {
 public:
  static Pool& instance() {
    static Pool* pool = new Pool;  // never destroyed: workers may outlive static destructors
    return *pool;
  }
  void submit(const std::shared_ptr<Job>& job, std::size_t helpers) {
    std::lock_guard<std::mutex> lock(m_);
    while (workers_ < helpers) {
      std::thread([this] { loop(); }).detach();
      ++workers_;
    }
    for (std::size_t i = 0; i < helpers; ++i) queue_.push_back(job);
    ready_.notify_all();
  }

 private:
  void loop() {
    for (;;) {
      std::shared_ptr<Job> job;
      {
        std::unique_lock<std::mutex> lock(m_);
        ready_.wait(lock, [this] { return !queue_.empty(); });
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      job->help();
    }
  }
  std::mutex m_;
  std::condition_variable ready_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::size_t workers_ = 0;
};

}  // namespace

void parallelBlocks(std::size_t threads, std::size_t n, std::size_t block,
                    const std::function<void(std::size_t, std::size_t)>& f) {
  block = std::max<std::size_t>(1, block);
  threads = std::min(threads, (n + block - 1) / block);
  if (threads <= 1) {
    if (n > 0) f(0, n);
    return;
  }
  auto job = std::make_shared<Job>();
  job->f = &f;
  job->n = n;
  job->block = block;
  Pool::instance().submit(job, threads - 1);
  // The caller works too, so the call completes even if no helper is free (a nested call from
  // inside a helper, or another thread's call holding the workers): blocks are claimed, never
  // assigned, and the results never depend on who ran them.
  job->work();
  std::unique_lock<std::mutex> lock(job->m);
  job->closed = true;
  job->done.wait(lock, [&] { return job->running == 0; });
  if (job->error) std::rethrow_exception(job->error);
}

}  // namespace poegrasp
