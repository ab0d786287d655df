#include "output.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "groundstar/common/error.hpp"

namespace groundstar::cli {

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  std::error_code ec;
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
