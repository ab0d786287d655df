#pragma once
// The simulation benchmark behind `groundstar bench sim`.

#include <string>

#include "commands.hpp"

namespace groundstar::cli {

struct SimBenchArgs {
  std::string scene = "yard";
  std::string vehicle;  // empty: the scene's
  int repeat = 5;
  std::string json;
};

/// Plans the scene's mission once, simulates it `repeat` times with exact boxes and with
/// the mesh alone, prints the real-time factor. Returns the exit code.
int run_sim_bench(const SimBenchArgs& args);

}  // namespace groundstar::cli
