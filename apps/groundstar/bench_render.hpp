#pragma once
// The rendering benchmark behind `groundstar bench render`.

#include <string>

namespace groundstar::cli {

struct RenderBenchArgs {
  std::string scene = "yard";
  std::string vehicle;  // empty: the scene's
  std::string json;
};

/// Plans and simulates the scene's mission to get its replay, then renders every frame at
/// 1280x720 (chase camera): once to memory (render frames/s) and once through ffmpeg to an
/// MP4 (render + encode frames/s, against the replay's real time). Returns the exit code.
int run_render_bench(const RenderBenchArgs& args);

}  // namespace groundstar::cli
