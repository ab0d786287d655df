#include "groundstar/common/parallel.hpp"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace groundstar {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  // hardware_concurrency() counts every online CPU, ignoring taskset and cpusets.
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

namespace {

// State shared by the threads of one parallel_for call.
class Loop {
 public:
  Loop(std::size_t n, const std::function<void(std::size_t)>& f) : n_(n), f_(f) {}

  void work() {
    // The flag is checked before taking an index and a taken index always runs, so the
    // indices that ran are a prefix of [0, n): none below the smallest failure is skipped.
    while (!failed_.load(std::memory_order_relaxed)) {
      const std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
      if (i >= n_) return;
      try {
        f_(i);
      } catch (...) {
        record(i, std::current_exception());
      }
    }
  }

  void rethrow_first() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void record(std::size_t i, std::exception_ptr e) {
    std::lock_guard lock(mutex_);
    if (!error_ || i < error_index_) {
      error_ = std::move(e);
      error_index_ = i;
    }
    failed_.store(true, std::memory_order_relaxed);
  }

  const std::size_t n_;
  const std::function<void(std::size_t)>& f_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::exception_ptr error_;  // of the smallest failing index so far
  std::size_t error_index_ = 0;
};

}  // namespace

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& f) {
  if (threads <= 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  Loop loop(n, f);
  const std::size_t extra = std::min(static_cast<std::size_t>(threads), n) - 1;
  std::vector<std::thread> workers;
  workers.reserve(extra);
  for (std::size_t t = 0; t < extra; ++t) {
    try {
      workers.emplace_back([&loop] { loop.work(); });
    } catch (const std::system_error&) {
      break;  // out of threads: the ones started (and this one) share the work
    }
  }
  loop.work();
  for (std::thread& w : workers) w.join();
  loop.rethrow_first();
}

}  // namespace groundstar
