#pragma once
// Small helpers for the CLI's outputs.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace groundstar::cli {

/// Writes `content` to `path` atomically: a temporary file beside it, then a rename, so an
/// interrupted run never leaves a half-written file under the final name. Creates parent
/// directories. Throws InputError naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// Throws InputError if `path` exists and is not a regular file (or a link to one), so a
/// command can refuse before doing its work.
void check_output_path(const std::filesystem::path& path);

/// A file written as a stream (telemetry, replays) that appears under its final name only
/// on commit(); destroyed uncommitted (an error, an interrupted run) it leaves nothing.
class AtomicOutputFile {
 public:
  /// Opens a temporary file beside `path`. Throws InputError naming the path on failure.
  explicit AtomicOutputFile(const std::filesystem::path& path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes and renames into place. Throws InputError on a failed write.
  void commit();

 private:
  std::filesystem::path path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// "12.3 KiB", "4.0 MiB".
std::string format_bytes(double bytes);

/// The median of `v` (the mean of the middle two for an even count); 0 when empty.
double median(std::vector<double> v);

}  // namespace groundstar::cli
