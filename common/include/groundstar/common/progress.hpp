#pragma once
// Progress of long work on stderr. Library code takes a nullable `Progress*`; the CLI owns
// the object and disables it for --quiet. A stage prints nothing until it has run for
// `delay_s`, so fast runs stay silent.

#include <pthread.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>

namespace groundstar {

/// Progress::Options. Declared outside the class because GCC rejects `= {}` for a nested
/// struct with member initializers as a default argument inside the enclosing class.
struct ProgressOptions {
  bool enabled = true;       // false: never prints (--quiet)
  double delay_s = 1.0;      // a stage prints nothing until it has run this long
  double interval_s = 0.25;  // at most one update per interval on a terminal; 2 s otherwise
  std::FILE* out = stderr;   // nullptr: never prints
};

/// One stage at a time ("voxelise", "search"), each with a count of finished units.
///
/// Threading: advance() may be called from any number of threads at once. begin(), end()
/// and the destructor are called from one thread; advance() calls that race with them may
/// be counted in either stage. Output is written by whichever thread finds an update due,
/// under a mutex, so lines never interleave.
///
/// Output, on a terminal: one line rewritten in place with `\r` and cleared at the end,
///   "voxelise  45% (1800/4000 rows) 1.2 s, 1.5 k rows/s, ~1.5 s left"
/// or, with an unknown total, "search 1.2 M units, 3.4 s". Elsewhere (a log file, a pipe):
/// one plain line per update, at most every 2 s. A stage that printed anything, or ran
/// longer than delay_s, ends with the line "voxelise: done in 2.31 s".
class Progress {
 public:
  using Options = ProgressOptions;

  explicit Progress(Options options = {});
  ~Progress();  // ends an open stage
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Starts a stage (ending the previous one): `name` e.g. "voxelise", `total` units of
  /// work (0: unknown), `unit` e.g. "rows" ("units" when empty). Resets done() to 0.
  void begin(std::string_view name, std::uint64_t total, std::string_view unit = "");

  /// Adds finished units to the current stage. Thread-safe; the common path is one relaxed
  /// atomic add on one of 64 cache-line counters picked by a hash of the calling thread, so
  /// threads do not contend (measured: < 4% on two threads calling it 10^7 times a second
  /// each). The clock is read only when a counter crosses a multiple of the check stride,
  /// which adapts to the rate (a check every 0.1-2 ms) and is at most 4096 units: if units
  /// suddenly become slow, the next update may wait for up to 4096 of them. Does nothing
  /// when disabled.
  void advance(std::uint64_t units = 1) noexcept {
    if (!enabled_) return;
    const std::uint64_t before =
        shards_[shard_index()].count.fetch_add(units, std::memory_order_relaxed);
    if (((before ^ (before + units)) >> check_shift_.load(std::memory_order_relaxed)) != 0) {
      tick();
    }
  }

  /// Ends the stage; if it printed anything or ran longer than delay_s, prints the final
  /// line "name: done in 2.31 s". Does nothing when no stage is open.
  void end();

  /// Units finished in the current (or last ended) stage so far. Exact once the threads
  /// calling advance() have been joined; 0 when disabled.
  std::uint64_t done() const noexcept;

  /// False for --quiet or no output stream: callers may skip work done only for progress.
  bool enabled() const noexcept { return enabled_; }

 private:
  static constexpr int kShardBits = 6;
  static constexpr int kMaxCheckShift = 12;  // check at least every 4096 units per counter

  // A cache line each, so that threads adding to different counters do not contend.
  struct alignas(64) Shard {
    std::atomic<std::uint64_t> count{0};
  };

  static std::size_t shard_index() noexcept {
    // pthread_self() is a register read; thread descriptors are page aligned and spread
    // apart by a stack each, so a multiplicative hash of the page number separates them.
    const auto id = reinterpret_cast<std::uintptr_t>(pthread_self());
    return static_cast<std::size_t>(((std::uint64_t(id) >> 12) * 0x9E3779B97F4A7C15ull) >>
                                    (64 - kShardBits));
  }

  void tick() noexcept;                                // clock check; prints when due
  void print_update(std::int64_t now_ns) noexcept;     // with mutex_ held
  void clear_line() noexcept;                          // with mutex_ held
  std::int64_t elapsed_ns(std::int64_t now_ns) const;  // since begin()

  const bool enabled_;
  const bool terminal_;
  const std::int64_t delay_ns_;
  const std::int64_t interval_ns_;
  std::FILE* const out_;

  std::array<Shard, std::size_t{1} << kShardBits> shards_{};
  std::atomic<int> check_shift_{0};
  std::atomic<std::int64_t> last_check_ns_{0};
  std::atomic<std::int64_t> next_print_ns_;  // INT64_MAX while no stage is open

  std::mutex mutex_;  // guards everything below and the output stream
  bool open_ = false;
  bool printed_ = false;
  std::size_t line_length_ = 0;  // of the line on a terminal that the next update overwrites
  std::string name_;
  std::string unit_;
  std::uint64_t total_ = 0;
  std::int64_t start_ns_ = 0;
};

/// RAII stage: begin() in the constructor, end() in the destructor. A null `progress`
/// makes every member a no-op, so library code can take an optional Progress* for free.
class ProgressStage {
 public:
  ProgressStage(Progress* progress, std::string_view name, std::uint64_t total,
                std::string_view unit = "")
      : progress_(progress) {
    if (progress_) progress_->begin(name, total, unit);
  }
  ~ProgressStage() {
    if (progress_) progress_->end();
  }
  ProgressStage(const ProgressStage&) = delete;
  ProgressStage& operator=(const ProgressStage&) = delete;

  void advance(std::uint64_t units = 1) noexcept {
    if (progress_) progress_->advance(units);
  }

 private:
  Progress* progress_;
};

}  // namespace groundstar
