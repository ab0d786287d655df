#pragma once
// Helpers for the libFuzzer targets: the readers under test take file names, so each input
// is written to a per-process temporary file first.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace groundstar::fuzz {

/// Writes `data` to $TMPDIR/gs_fuzz_<pid>_<tag><ext> (replaced on every call) and returns it.
inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size,
                                         const std::string& tag, const std::string& ext) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() /
      ("gs_fuzz_" + std::to_string(static_cast<long>(::getpid())) + "_" + tag + ext);
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

}  // namespace groundstar::fuzz
