#include "groundstar/common/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace groundstar {

namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
// Check-stride targets: closer checks waste clock reads, sparser ones delay updates.
constexpr std::int64_t kMinCheckGapNs = 100'000;
constexpr std::int64_t kMaxCheckGapNs = 2'000'000;
// Off a terminal every update is a new line in a log, so they are kept sparse.
constexpr double kPlainIntervalS = 2.0;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Negative and NaN become 0; huge values saturate (about 30 years) instead of overflowing.
std::int64_t seconds_to_ns(double s) {
  if (!(s > 0.0)) return 0;
  if (s > 1e9) return 1'000'000'000'000'000'000;
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}

struct Text {
  char s[32];
};

// "950", "12.3 k", "1.2 M": short enough to read at a glance while it changes.
Text format_count(std::uint64_t n) {
  Text t{};
  if (n < 10'000) {
    std::snprintf(t.s, sizeof t.s, "%llu", static_cast<unsigned long long>(n));
    return t;
  }
  static constexpr const char* kSuffix[] = {"k", "M", "G", "T", "P", "E"};
  double v = static_cast<double>(n) / 1e3;
  int i = 0;
  while (v >= 1e3 && i < 5) {
    v /= 1e3;
    ++i;
  }
  std::snprintf(t.s, sizeof t.s, v < 100.0 ? "%.1f %s" : "%.0f %s", v, kSuffix[i]);
  return t;
}

Text format_duration(double s) {
  Text t{};
  if (s < 60.0) {
    std::snprintf(t.s, sizeof t.s, "%.1f s", s);
  } else if (s < 3600.0) {
    const long total = std::lround(s);
    std::snprintf(t.s, sizeof t.s, "%ld min %02ld s", total / 60, total % 60);
  } else {
    const long total = std::lround(s / 60.0);
    std::snprintf(t.s, sizeof t.s, "%ld h %02ld min", total / 60, total % 60);
  }
  return t;
}

// "7.3 cases/s", "1.2 k rows/s", "12 cases/min": the rate so far, in whole-ish units.
Text format_rate(double per_s, const std::string& unit) {
  Text t{};
  if (per_s >= 10'000.0) {
    std::snprintf(t.s, sizeof t.s, "%.12s %.10s/s", format_count(std::uint64_t(per_s)).s,
                  unit.c_str());
  } else if (per_s >= 1.0) {
    std::snprintf(t.s, sizeof t.s, per_s < 100.0 ? "%.1f %.10s/s" : "%.0f %.10s/s", per_s,
                  unit.c_str());
  } else {
    std::snprintf(t.s, sizeof t.s, "%.1f %.10s/min", per_s * 60.0, unit.c_str());
  }
  return t;
}

}  // namespace

Progress::Progress(Options options)
    : enabled_(options.enabled && options.out != nullptr),
      terminal_(enabled_ && ::isatty(::fileno(options.out)) == 1),
      delay_ns_(seconds_to_ns(options.delay_s)),
      interval_ns_(seconds_to_ns(terminal_ ? options.interval_s
                                           : std::max(options.interval_s, kPlainIntervalS))),
      out_(options.out),
      next_print_ns_(kNever) {}

Progress::~Progress() { end(); }

void Progress::begin(std::string_view name, std::uint64_t total, std::string_view unit) {
  end();
  if (!enabled_) return;  // --quiet: not even the name is copied
  std::lock_guard lock(mutex_);
  name_.assign(name);
  unit_.assign(unit.empty() ? std::string_view("units") : unit);
  total_ = total;
  for (Shard& s : shards_) s.count.store(0, std::memory_order_relaxed);
  printed_ = false;
  line_length_ = 0;
  open_ = true;
  start_ns_ = now_ns();
  // Check from the first unit on: the previous stage's stride may suit slower units badly.
  check_shift_.store(0, std::memory_order_relaxed);
  last_check_ns_.store(start_ns_, std::memory_order_relaxed);
  next_print_ns_.store(start_ns_ + delay_ns_, std::memory_order_relaxed);
}

void Progress::end() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (!open_) return;
  open_ = false;
  next_print_ns_.store(kNever, std::memory_order_relaxed);
  const std::int64_t elapsed = elapsed_ns(now_ns());
  if (!printed_ && elapsed < delay_ns_) return;  // a fast stage stays silent
  clear_line();
  std::fprintf(out_, "%s: done in %.2f s\n", name_.c_str(), static_cast<double>(elapsed) * 1e-9);
  std::fflush(out_);
}

std::uint64_t Progress::done() const noexcept {
  std::uint64_t sum = 0;
  for (const Shard& s : shards_) sum += s.count.load(std::memory_order_relaxed);
  return sum;
}

std::int64_t Progress::elapsed_ns(std::int64_t now) const {
  return std::max<std::int64_t>(0, now - start_ns_);
}

void Progress::tick() noexcept {
  const std::int64_t now = now_ns();
  // Adapt the stride to the rate of units: a gap is the time since the last check by any
  // thread, so the combined check rate is what is held between the two targets.
  const std::int64_t gap = now - last_check_ns_.exchange(now, std::memory_order_relaxed);
  const int shift = check_shift_.load(std::memory_order_relaxed);
  if (gap < kMinCheckGapNs) {
    if (shift < kMaxCheckShift) check_shift_.store(shift + 1, std::memory_order_relaxed);
  } else if (gap > kMaxCheckGapNs && shift > 0) {
    // Units slowed down: shrink at once rather than by one halving per (now rare) check.
    int s = shift;
    for (std::int64_t g = gap; g > kMaxCheckGapNs && s > 0; g /= 2) --s;
    check_shift_.store(s, std::memory_order_relaxed);
  }

  if (now < next_print_ns_.load(std::memory_order_relaxed)) return;
  // Workers never wait for the printer: whoever holds the lock prints this update.
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  if (!open_ || now < next_print_ns_.load(std::memory_order_relaxed)) return;
  print_update(now);
  next_print_ns_.store(now + interval_ns_, std::memory_order_relaxed);
}

void Progress::print_update(std::int64_t now) noexcept {
  const std::uint64_t units = done();
  const double elapsed_s = static_cast<double>(elapsed_ns(now)) * 1e-9;
  char line[256];
  int n = 0;
  if (total_ > 0) {
    const double fraction = std::min(1.0, static_cast<double>(units) / static_cast<double>(total_));
    n = std::snprintf(line, sizeof line, "%s %3d%% (%llu/%llu %s) %s", name_.c_str(),
                      static_cast<int>(fraction * 100.0), static_cast<unsigned long long>(units),
                      static_cast<unsigned long long>(total_), unit_.c_str(),
                      format_duration(elapsed_s).s);
    if (units > 0 && elapsed_s > 0.0 && n >= 0 && static_cast<std::size_t>(n) < sizeof line) {
      n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ", %s",
                         format_rate(static_cast<double>(units) / elapsed_s, unit_).s);
    }
    if (units > 0 && units < total_ && n >= 0 && static_cast<std::size_t>(n) < sizeof line) {
      // Assumes the remaining units take as long as the finished ones did on average.
      const double left_s =
          elapsed_s * static_cast<double>(total_ - units) / static_cast<double>(units);
      n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ", ~%s left",
                         format_duration(left_s).s);
    }
  } else {
    n = std::snprintf(line, sizeof line, "%s %s %s, %s", name_.c_str(), format_count(units).s,
                      unit_.c_str(), format_duration(elapsed_s).s);
  }
  if (n < 0) return;
  const std::size_t length = std::min(static_cast<std::size_t>(n), sizeof line - 1);

  if (terminal_) {
    std::fputc('\r', out_);
    std::fwrite(line, 1, length, out_);
    // Blank the tail of a longer previous line ('\r' only moves the cursor).
    for (std::size_t i = length; i < line_length_; ++i) std::fputc(' ', out_);
    line_length_ = length;
  } else {
    std::fwrite(line, 1, length, out_);
    std::fputc('\n', out_);
  }
  std::fflush(out_);
  printed_ = true;
}

void Progress::clear_line() noexcept {
  if (!terminal_ || line_length_ == 0) return;
  std::fputc('\r', out_);
  for (std::size_t i = 0; i < line_length_; ++i) std::fputc(' ', out_);
  std::fputc('\r', out_);
  line_length_ = 0;
}

}  // namespace groundstar
