#include "groundstar/common/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace groundstar {
namespace {

TEST(ResolveThreads, PositiveIsKeptOtherwiseAllHardwareThreads) {
  EXPECT_EQ(resolve_threads(1), 1);
  EXPECT_EQ(resolve_threads(3), 3);
  EXPECT_GE(resolve_threads(0), 1);
  EXPECT_EQ(resolve_threads(-1), resolve_threads(0));
}

TEST(ParallelFor, EveryIndexRunsExactlyOnce) {
  for (std::size_t n = 0; n <= 100; ++n) {
    for (int threads = 1; threads <= 8; ++threads) {
      auto runs = std::make_unique<std::atomic<int>[]>(n + 1);
      parallel_for(n, threads, [&](std::size_t i) { runs[i].fetch_add(1); });
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(runs[i].load(), 1) << "n " << n << " threads " << threads << " index " << i;
      }
    }
  }
}

TEST(ParallelFor, RethrowsTheSmallestFailingIndex) {
  for (int threads : {1, 2, 4, 8}) {
    for (int repeat = 0; repeat < 20; ++repeat) {
      std::vector<std::atomic<bool>> ran(200);
      try {
        parallel_for(200, threads, [&](std::size_t i) {
          ran[i] = true;
          if (i == 37 || i == 38 || i >= 120) throw std::runtime_error(std::to_string(i));
        });
        FAIL() << "did not throw";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "37") << "threads " << threads;
      }
      for (std::size_t i = 0; i < 37; ++i) ASSERT_TRUE(ran[i]) << "index " << i << " skipped";
    }
  }
}

TEST(ParallelFor, SkipsTheRestAfterAFailure) {
  std::atomic<int> calls{0};
  EXPECT_THROW(parallel_for(100'000, 4,
                            [&](std::size_t) {
                              calls.fetch_add(1);
                              throw std::logic_error("stop");
                            }),
               std::logic_error);
  EXPECT_LE(calls.load(), 4);  // each thread took at most one index before seeing the flag
}

TEST(ParallelFor, OneThreadRunsInOrderOnTheCallingThread) {
  for (int threads : {1, 0, -3}) {
    std::vector<std::size_t> order;
    std::vector<std::thread::id> ids;
    parallel_for(50, threads, [&](std::size_t i) {
      order.push_back(i);
      ids.push_back(std::this_thread::get_id());
    });
    ASSERT_EQ(order.size(), 50u);
    for (std::size_t i = 0; i < order.size(); ++i) {
      EXPECT_EQ(order[i], i);
      EXPECT_EQ(ids[i], std::this_thread::get_id());
    }
  }
}

TEST(ParallelFor, SingleIndexRunsOnTheCallingThread) {
  std::thread::id id;
  parallel_for(1, 8, [&](std::size_t) { id = std::this_thread::get_id(); });
  EXPECT_EQ(id, std::this_thread::get_id());
}

TEST(ParallelFor, RunsCallsConcurrently) {
  // Index 0 and 1 wait for each other: this only finishes in time on two threads.
  std::atomic<int> arrived{0};
  std::atomic<bool> met{true};
  parallel_for(2, 2, [&](std::size_t) {
    arrived.fetch_add(1);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (arrived.load() < 2) {
      if (std::chrono::steady_clock::now() > deadline) {
        met = false;
        return;
      }
      std::this_thread::yield();
    }
  });
  EXPECT_TRUE(met.load());
}

}  // namespace
}  // namespace groundstar
