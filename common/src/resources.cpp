#include "groundstar/common/resources.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>

namespace groundstar {

std::size_t peak_rss_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0 || usage.ru_maxrss <= 0) return 0;
  // Linux reports ru_maxrss in KiB (macOS would use bytes).
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;
}

std::size_t current_rss_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  // Fields: total program size, resident set, ... all in pages.
  unsigned long long size_pages = 0;
  unsigned long long resident_pages = 0;
  const int read = std::fscanf(f, "%llu %llu", &size_pages, &resident_pages);
  std::fclose(f);
  const long page = sysconf(_SC_PAGESIZE);
  if (read != 2 || page <= 0) return 0;
  return static_cast<std::size_t>(resident_pages) * static_cast<std::size_t>(page);
}

}  // namespace groundstar
