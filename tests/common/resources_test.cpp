#include "groundstar/common/resources.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <numeric>
#include <vector>

namespace groundstar {
namespace {

constexpr std::size_t kMiB = std::size_t{1} << 20;

TEST(Resources, ReportsResidentMemory) {
  const std::size_t current = current_rss_bytes();
  const std::size_t peak = peak_rss_bytes();
  EXPECT_GT(current, 0u);
  EXPECT_GT(peak, 0u);
  // The kernel's per-thread RSS counters are approximate; allow a little slack.
  EXPECT_GE(peak + kMiB, current);
}

TEST(Resources, GrowWhenABufferIsTouched) {
  const std::size_t peak_before = peak_rss_bytes();
  const std::size_t current_before = current_rss_bytes();
  {
    std::vector<char> buffer(64 * kMiB, 1);
    // The compiler must assume the buffer is read here, so it cannot drop the allocation.
    asm volatile("" : : "r"(buffer.data()) : "memory");
    const long sum = std::accumulate(buffer.begin(), buffer.end(), 0L);
    EXPECT_EQ(sum, static_cast<long>(64 * kMiB));
    EXPECT_GE(current_rss_bytes(), current_before + 50 * kMiB);
  }
  EXPECT_GE(peak_rss_bytes(), peak_before + 50 * kMiB);
}

}  // namespace
}  // namespace groundstar
