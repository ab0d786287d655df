#pragma once
// Files a user, or an attacker, hands us. What is really at a path (a FIFO must not hang a
// run, a directory is not "no such file"), the folders a world's files may come from (its
// reach), and values echoed into one-line messages without a file's contents.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace groundstar::files {

/// Size caps, in bytes, of what groundstar reads. A hand-written YAML file is kilobytes; the
/// largest real meshes seen are hundreds of megabytes.
inline constexpr std::uintmax_t kMaxYamlFileBytes = 16ull << 20;   // scenes, vehicles, sweeps
inline constexpr std::uintmax_t kMaxJsonFileBytes = 256ull << 20;  // plans, sweep records
inline constexpr std::uintmax_t kMaxMeshFileBytes = 1ull << 30;    // a mesh and each sidecar
inline constexpr std::uintmax_t kMaxReplayFileBytes = 1ull << 30;  // replay logs

/// Why `path` cannot be read as a regular file: "no such file", "it is a directory", "it is
/// a FIFO", "it is a socket", "it is a device", "a symlink loop", "permission denied",
/// "not a regular file"; empty when it can. Never opens the file (a FIFO would block).
[[nodiscard]] std::string why_unreadable(const std::filesystem::path& path);

/// Throws InputError "NAME: cannot open file (WHY)" unless `path` is a readable regular
/// file, and "NAME: file is N bytes, over the limit of M" when it exceeds `max_bytes`.
/// Returns its size in bytes.
std::uintmax_t check_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                                const std::string& name);

/// The whole file, checked as above; throws InputError naming `name` on a read error.
[[nodiscard]] std::string read_input_file(const std::filesystem::path& path,
                                          std::uintmax_t max_bytes, const std::string& name);

/// The folders a file may name other files in: the folder of the naming file plus any the
/// user allowed (--allow-dir). Paths are compared after following every symlink, so a link
/// out of a folder, an absolute path or `../..` leads outside. A default Reach holds no
/// folder and refuses every file.
class Reach {
 public:
  Reach() = default;
  /// The folder holding `file` (the working directory for a bare name) plus `allowed`.
  static Reach of_file(const std::filesystem::path& file,
                       const std::vector<std::filesystem::path>& allowed = {});

  /// Whether `path` (relative to the working directory) lies inside one of the folders.
  bool contains(const std::filesystem::path& path) const;

  /// `written`, as it appears in field `where` of the file `naming_file`, resolved against
  /// that file's folder. Throws InputError naming `where` (if not empty), the value and the
  /// folders when it leads outside them. Does not check what is there.
  std::filesystem::path resolve(const std::filesystem::path& naming_file,
                                const std::string& written, const std::string& where) const;

  /// The folders, for messages: "'a', 'b'".
  std::string describe() const;

 private:
  std::vector<std::filesystem::path> folders_;  // canonical
};

/// `s` in lower case (ASCII letters only: file extensions, header keywords).
[[nodiscard]] std::string to_lower(std::string s);
/// The extension of `file` in lower case (".PCD" -> ".pcd"), which says its format; empty
/// when it has none.
[[nodiscard]] std::string extension_of(const std::filesystem::path& file);

/// `value` for a one-line message: newlines, tabs and other control bytes escaped (`\n`, `\t`,
/// `\xNN`), cut to at most `max_chars` characters ending in "..." when longer.
[[nodiscard]] std::string echo(std::string_view value, std::size_t max_chars = 80);

/// nlohmann::json's parse error message for a user: "parse error at line 3, column 7:
/// syntax error while parsing object - unexpected end of input", without the exception id
/// and without the text it last read.
[[nodiscard]] std::string json_parse_error(std::string_view what);

}  // namespace groundstar::files
