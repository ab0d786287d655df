#include "output.hpp"

#include <unistd.h>

#include <algorithm>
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

AtomicOutputFile::AtomicOutputFile(const std::filesystem::path& path_in) {
  std::error_code ec;
  // Never over a device, directory or other special file; through a link to its target.
  path_ = checked_target(path_in);
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path(), ec);
  tmp_ = path_.string() + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(path_.string() + ": cannot write file");
}

AtomicOutputFile::~AtomicOutputFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

void AtomicOutputFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  std::error_code ec;
  if (!ok) {
    std::filesystem::remove(tmp_, ec);
    committed_ = true;
    throw InputError(path_.string() + ": write failed");
  }
  std::filesystem::rename(tmp_, path_, ec);
  committed_ = true;
  if (ec) {
    std::filesystem::remove(tmp_, ec);
    throw InputError(path_.string() + ": cannot rename temporary file into place");
  }
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  AtomicOutputFile out(path);
  out.stream() << content;
  out.commit();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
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
