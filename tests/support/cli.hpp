#pragma once
// Runs the groundstar binary (GS_CLI_PATH) for end-to-end tests.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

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

}  // namespace groundstar::testing
