#include "output.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "groundstar/common/error.hpp"

namespace groundstar::cli {

namespace {
// Through a symlink to its target, so the link survives.
std::filesystem::path resolve_target(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_symlink(path, ec)) return path;
  const std::filesystem::path target = std::filesystem::read_symlink(path, ec);
  if (ec) return path;
  return target.is_absolute() ? target : path.parent_path() / target;
}

// The file a write lands in, refused unless it is absent or a regular file.
std::filesystem::path checked_target(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path target = resolve_target(path);
  if (std::filesystem::exists(target, ec) && !std::filesystem::is_regular_file(target, ec)) {
    throw InputError(path.string() + ": exists and is not a regular file; not replacing it");
  }
  return target;
}
}  // namespace

void check_output_path(const std::filesystem::path& path) { checked_target(path); }

void write_file_atomic(const std::filesystem::path& path_in, const std::string& content) {
  std::error_code ec;
  // Never over a device, directory or other special file; through a link to its target.
  const std::filesystem::path path = checked_target(path_in);
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp =
      path.string() + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot write file");
    out << content;
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      throw InputError(path.string() + ": write failed");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path.string() + ": cannot rename temporary file into place");
  }
}

std::string format_bytes(double bytes) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  if (bytes < 1024.0) {
    os << bytes << " B";
  } else if (bytes < 1024.0 * 1024.0) {
    os << bytes / 1024.0 << " KiB";
  } else {
    os << bytes / (1024.0 * 1024.0) << " MiB";
  }
  return os.str();
}

}  // namespace groundstar::cli
