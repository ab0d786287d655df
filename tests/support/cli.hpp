#pragma once
// Runs the groundstar binary (GS_CLI_PATH) for end-to-end tests.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace groundstar::testing {

struct CliOutput {
  int code = -1;
  std::string out;  // stdout and stderr
};

/// Runs `prefix GS_CLI_PATH args` through the shell (a prefix such as "timeout 20 " or
/// "VAR=x "); stderr is merged into `out`.
inline CliOutput run_cli_prefixed(const std::string& prefix, const std::string& args) {
  const std::string cmd = prefix + std::string(GS_CLI_PATH) + " " + args + " 2>&1";
  CliOutput r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), int(buf.size()), p)) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// `args` go through the shell as written; stderr is merged into `out`.
inline CliOutput run_cli(const std::string& args) { return run_cli_prefixed("", args); }

/// The whitespace-separated words of `text`.
inline std::vector<std::string> words(std::string_view text) {
  std::istringstream in{std::string(text)};
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

/// The words of the first line of `out` that begins with the words `first`; empty when no
/// line does. Human output is matched by its words, never by its column padding.
inline std::vector<std::string> line_words(const std::string& out,
                                           std::initializer_list<std::string_view> first) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> w = words(line);
    if (w.size() < first.size()) continue;
    bool match = true;
    std::size_t i = 0;
    for (std::string_view f : first) match = match && w[i++] == f;
    if (match && !w.empty()) return w;
  }
  return {};
}

/// Whether a line of `out` begins with the words `first`, however they are spaced:
/// has_line_words(out, {"ran", "6,", "skipped", "0"}) matches "ran      6, skipped 0 ...".
inline bool has_line_words(const std::string& out, std::initializer_list<std::string_view> first) {
  return !line_words(out, first).empty();
}

}  // namespace groundstar::testing
