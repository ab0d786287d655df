#pragma once
// Writing output files safely: checked before any work, written atomically, never over an
// input or over what a run did not create.

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "groundstar/common/temp_files.hpp"

namespace groundstar {

/// Writes `content` to `path` atomically: a temporary file beside it, then a rename, so an
/// interrupted run never leaves a half-written file under the final name. A symlink at
/// `path` is replaced, never written through. The folder must exist. Throws InputError
/// naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// The files one command reads and writes. Every output is checked when it is added, before
/// any work: absent, a regular file or a symlink (replaced, not followed) is there, and its
/// folder exists and may be written (with `make_parents`, --mkdir, a missing one is
/// created); and against every input added before or after it: a run never writes over a
/// file it reads (`plan s.yaml --json s.yaml`), under any name.
class OutputPlan {
 public:
  explicit OutputPlan(bool make_parents = false) : make_parents_(make_parents) {}
  /// A file the command reads; names that are no file (built-in scenes) are ignored.
  void add_input(const std::filesystem::path& path);
  /// Throws InputError naming `flag` ("--json") when `path` cannot be written.
  void add_output(const std::filesystem::path& path, const std::string& flag);

 private:
  void check(const std::filesystem::path& output, const std::string& flag,
             const std::filesystem::path& input) const;
  bool make_parents_;
  std::vector<std::filesystem::path> inputs_;
  std::vector<std::pair<std::filesystem::path, std::string>> outputs_;
};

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
  std::unique_ptr<TempFileGuard> guard_;
  std::ofstream out_;
  bool committed_ = false;
};

/// "12.3 KiB", "4.0 MiB".
[[nodiscard]] std::string format_bytes(double bytes);

/// The median of `v` (the mean of the middle two for an even count); 0 when empty.
[[nodiscard]] double median(std::vector<double> v);

}  // namespace groundstar
