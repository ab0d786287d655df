#include "groundstar/common/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>

#include "groundstar/common/error.hpp"

namespace groundstar::files {

namespace fs = std::filesystem;

namespace {

std::string why_from_errno(int err) {
  switch (err) {
    case ENOENT:
      return "no such file";
    case ENOTDIR:
      return "a part of the path is not a directory";
    case ELOOP:
      return "a symlink loop";
    case EACCES:
    case EPERM:
      return "permission denied";
    case ENAMETOOLONG:
      return "the name is too long";
    default:
      return std::string("unreadable: errno ") + std::to_string(err);
  }
}

std::string why_from_mode(mode_t mode) {
  if (S_ISREG(mode)) return {};
  if (S_ISDIR(mode)) return "it is a directory";
  if (S_ISFIFO(mode)) return "it is a FIFO";
  if (S_ISSOCK(mode)) return "it is a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "it is a device";
  return "not a regular file";
}

std::string over_limit(const std::string& name, std::uintmax_t size, std::uintmax_t max_bytes) {
  return name + ": file is " + std::to_string(size) + " bytes, over the limit of " +
         std::to_string(max_bytes);
}

// Every symlink followed; a path whose folders do not exist yet is kept as written, made
// absolute. A loop (or another failure) falls back to the lexical form, which a caller
// then reports as what it is.
fs::path canonical_form(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  if (ec) c = fs::absolute(p, ec).lexically_normal();
  return c;
}

bool is_inside(const fs::path& path, const fs::path& folder) {
  auto p = path.begin();
  for (auto f = folder.begin(); f != folder.end(); ++f, ++p) {
    if (f->empty()) continue;  // the trailing "" of "/a/b/"
    if (p == path.end() || *p != *f) return false;
  }
  return true;
}

}  // namespace

namespace {
// What is at `path` (filled in `st`), or why it cannot be read as a regular file.
std::string inspect(const fs::path& path, struct stat& st) {
  if (::stat(path.c_str(), &st) != 0) return why_from_errno(errno);
  std::string why = why_from_mode(st.st_mode);
  if (!why.empty()) return why;
  if (::access(path.c_str(), R_OK) != 0) return why_from_errno(errno);
  return {};
}
}  // namespace

std::string why_unreadable(const fs::path& path) {
  struct stat st {};
  return inspect(path, st);
}

std::uintmax_t check_input_file(const fs::path& path, std::uintmax_t max_bytes,
                                const std::string& name) {
  struct stat st {};
  const std::string why = inspect(path, st);
  if (!why.empty()) throw InputError(name + ": cannot open file (" + why + ")");
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes) throw InputError(over_limit(name, size, max_bytes));
  return size;
}

std::string read_input_file(const fs::path& path, std::uintmax_t max_bytes,
                            const std::string& name) {
  check_input_file(path, max_bytes, name);
  // Non-blocking, so a file swapped for a FIFO after the check still cannot hang the read;
  // the descriptor's own type is what is read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(name + ": cannot open file (" + why_from_errno(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(name + ": cannot open file (" + why_from_mode(st.st_mode) + ")");
  }
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw InputError(name + ": read failed (" + why_from_errno(err) + ")");
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {  // it grew since the check
      ::close(fd);
      throw InputError(over_limit(name, text.size(), max_bytes));
    }
  }
  ::close(fd);
  return text;
}

Reach Reach::of_file(const fs::path& file, const std::vector<fs::path>& allowed) {
  Reach r;
  const fs::path folder = file.parent_path();
  r.folders_.push_back(canonical_form(folder.empty() ? fs::path(".") : folder));
  for (const auto& a : allowed) r.folders_.push_back(canonical_form(a));
  return r;
}

bool Reach::contains(const fs::path& path) const {
  const fs::path c = canonical_form(path);
  return std::any_of(folders_.begin(), folders_.end(),
                     [&](const fs::path& f) { return is_inside(c, f); });
}

fs::path Reach::resolve(const fs::path& naming_file, const std::string& written,
                        const std::string& where) const {
  const fs::path p(written);
  const fs::path path = p.is_absolute() ? p : naming_file.parent_path() / p;
  if (!contains(path)) {
    const std::string why = "outside the folders this file may read (" + describe() +
                            "); --allow-dir DIR allows another";
    throw InputError(where.empty() ? why : where + " = '" + echo(written) + "': " + why);
  }
  return path;
}

std::string Reach::describe() const {
  if (folders_.empty()) return "none";
  std::string out;
  for (const auto& f : folders_) out += (out.empty() ? "'" : ", '") + echo(f.string()) + "'";
  return out;
}

std::string to_lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string extension_of(const fs::path& file) { return to_lower(file.extension().string()); }

std::string echo(std::string_view value, std::size_t max_chars) {
  std::string out;
  for (const char ch : value) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += ch;
    }
    if (out.size() > max_chars) break;
  }
  if (out.size() > max_chars) {
    out.resize(max_chars > 3 ? max_chars - 3 : 0);
    // Never end inside a UTF-8 sequence: drop continuation bytes and their lead.
    while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0) == 0x80) out.pop_back();
    if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xC0) out.pop_back();
    out += "...";
  }
  return out;
}

std::string json_parse_error(std::string_view what) {
  if (what.rfind("[json.exception.", 0) == 0) {
    const auto close = what.find("] ");
    if (close != std::string_view::npos) what.remove_prefix(close + 2);
  }
  const auto last = what.find("; last read:");
  if (last != std::string_view::npos) what = what.substr(0, last);
  return echo(what, 200);
}

}  // namespace groundstar::files
