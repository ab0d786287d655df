#pragma once
// Temporary files a run writes before renaming them into place, removed when the process is
// stopped by SIGINT or SIGTERM (a killed `render replay` left 122 MB behind), and left-overs
// of a crashed run removed by the next one.

#include <filesystem>

namespace groundstar {

/// Installs SIGINT and SIGTERM handlers that remove every registered temporary file, then
/// end the process as the signal would have. Call once, early in main.
void install_temp_file_cleanup();

/// Registers `path` for removal on SIGINT/SIGTERM while the guard lives (it does not
/// remove the file itself). At most 64 at once; more are simply not guarded.
class TempFileGuard {
 public:
  explicit TempFileGuard(const std::filesystem::path& path);
  ~TempFileGuard();
  TempFileGuard(const TempFileGuard&) = delete;
  TempFileGuard& operator=(const TempFileGuard&) = delete;

 private:
  int slot_ = -1;
};

/// The name of a temporary file of this process beside `path`: "NAME.tmp.PID".
[[nodiscard]] std::filesystem::path temp_path_for(const std::filesystem::path& path);

/// Removes "NAME.tmp.PID" files beside `path` whose process no longer runs: what a crashed
/// or killed run of an earlier groundstar left.
void remove_stale_temp_files(const std::filesystem::path& path);

}  // namespace groundstar
