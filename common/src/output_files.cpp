#include "groundstar/common/output_files.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"

namespace groundstar {

namespace fs = std::filesystem;

namespace {
// An output replaces a regular file or a symlink (the link itself); never a directory, a
// device, a FIFO or a socket.
void refuse_special(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st) && !fs::is_symlink(st)) {
    throw InputError(files::echo(path.string()) + ": exists and is not a regular file (" +
                     files::why_unreadable(path) + "); not replacing it");
  }
}

// The checks of OutputPlan::add_output that need no other file.
void check_output_path(const fs::path& path, bool make_parents) {
  const std::string name = files::echo(path.string());
  refuse_special(path);
  std::error_code ec;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const fs::file_status ds = fs::status(dir, ec);
  if (!fs::exists(ds)) {
    if (!make_parents) {
      throw InputError(name + ": folder '" + files::echo(dir.string()) +
                       "' does not exist (--mkdir creates it)");
    }
    fs::create_directories(dir, ec);
    if (ec) {
      throw InputError(name + ": cannot create folder '" + files::echo(dir.string()) + "' (" +
                       ec.message() + ")");
    }
  } else if (!fs::is_directory(ds)) {
    throw InputError(name + ": '" + files::echo(dir.string()) + "' is not a folder");
  }
  // The temporary file and the rename need the folder writable (and searchable).
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError(name + ": cannot write in folder '" + files::echo(dir.string()) + "' (" +
                     std::strerror(errno) + ")");
  }
}
}  // namespace

void OutputPlan::check(const fs::path& output, const std::string& flag,
                       const fs::path& input) const {
  std::error_code ec;
  // A symlink output is replaced, so only the output's own name can clobber the input.
  if (fs::is_symlink(fs::symlink_status(output, ec))) return;
  if (fs::equivalent(output, input, ec)) {
    throw InputError(flag + " = '" + files::echo(output.string()) + "': is an input of this run (" +
                     files::echo(input.string()) + "); not writing over it");
  }
}

void OutputPlan::add_input(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return;
  for (const auto& [output, flag] : outputs_) check(output, flag, path);
  inputs_.push_back(path);
}

void OutputPlan::add_output(const fs::path& path, const std::string& flag) {
  try {
    check_output_path(path, make_parents_);
  } catch (const InputError& e) {
    throw InputError(flag + " = " + e.what());
  }
  for (const fs::path& input : inputs_) check(path, flag, input);
  for (const auto& [other, other_flag] : outputs_) {
    std::error_code ec;
    if (fs::weakly_canonical(other, ec) == fs::weakly_canonical(path, ec)) {
      throw InputError(flag + " = '" + files::echo(path.string()) + "': also given to " +
                       other_flag);
    }
  }
  outputs_.emplace_back(path, flag);
}

AtomicOutputFile::AtomicOutputFile(const fs::path& path) : path_(path) {
  refuse_special(path_);
  remove_stale_temp_files(path_);
  tmp_ = temp_path_for(path_);
  guard_ = std::make_unique<TempFileGuard>(tmp_);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    throw InputError(path_.string() + ": cannot write file (" + std::strerror(errno) + ")");
  }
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
    throw InputError(path_.string() + ": write failed (disk full?)");
  }
  // rename() replaces a symlink at path_ itself, never its target.
  std::filesystem::rename(tmp_, path_, ec);
  committed_ = true;
  if (ec) {
    std::filesystem::remove(tmp_, ec);
    throw InputError(path_.string() + ": cannot rename temporary file into place (" + ec.message() +
                     ")");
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

}  // namespace groundstar
