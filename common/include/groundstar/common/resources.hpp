#pragma once
// Memory use of this process, for run reports and benchmarks (Linux: getrusage, /proc).

#include <cstddef>

namespace groundstar {

/// Peak resident memory of this process so far, bytes (getrusage ru_maxrss). 0 if unknown.
[[nodiscard]] std::size_t peak_rss_bytes();

/// Current resident memory, bytes (/proc/self/statm). 0 if unknown.
[[nodiscard]] std::size_t current_rss_bytes();

}  // namespace groundstar
