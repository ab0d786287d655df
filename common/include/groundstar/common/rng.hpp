#pragma once
// A small, fixed random generator. std:: distributions differ between standard libraries,
// so anything generated from a seed (scenes, test worlds) uses this instead.

#include <cstdint>

namespace groundstar {

/// splitmix64 (Steele, Lea, Flood 2014): the same sequence for a seed on every platform.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform integer in [lo, hi] (modulo bias is negligible for small ranges).
  int uniform(int lo, int hi) { return lo + static_cast<int>(next() % std::uint64_t(hi - lo + 1)); }

 private:
  std::uint64_t state_;
};

}  // namespace groundstar
