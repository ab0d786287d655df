#pragma once
// Small helpers for the CLI's outputs.

#include <filesystem>
#include <string>

namespace groundstar::cli {

/// Writes `content` to `path` atomically: a temporary file beside it, then a rename, so an
/// interrupted run never leaves a half-written file under the final name. Creates parent
/// directories. Throws InputError naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// Throws InputError if `path` exists and is not a regular file (or a link to one), so a
/// command can refuse before doing its work.
void check_output_path(const std::filesystem::path& path);

/// "12.3 KiB", "4.0 MiB".
std::string format_bytes(double bytes);

}  // namespace groundstar::cli
