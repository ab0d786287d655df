#pragma once
// Shared by `groundstar render` and `groundstar bench render`.

#include <cstdint>
#include <optional>
#include <string>

#include "groundstar/render/scene.hpp"
#include "groundstar/sim/replay.hpp"

namespace groundstar::cli {

/// "WxH" -> (W, H), checked by render::check_image_size. Throws InputError naming `flag`.
std::pair<int, int> parse_size(const std::string& text, const std::string& flag);

/// The world a replay was recorded in: `scene` if given, else the header's scene
/// ("builtin:yard" -> yard). Throws InputError naming the replay when it cannot be loaded.
render::SceneDesc replay_scene(const sim::ReplayHeader& header, const std::string& scene,
                               const std::string& replay_file);

/// `groundstar render replay`'s options.
struct ReplayArgs {
  std::string replay, scene, camera = "chase", size = "1280x720", output;
  std::optional<double> fps;  // none: the replay's rate
  // An hour (sim::kMaxSimTimeS) at 60 fps: a replay with a broken clock cannot render for days.
  std::int64_t max_frames = 216000;
  bool quiet = false;
  bool mkdir = false;  // create the output's folder
};

/// Renders the replay file `a.replay` to `a.output` (a video by extension, or a directory of
/// PNGs) and prints one line. `world`: the scene to draw; none: `a.scene`, else the one the
/// replay names. Throws InputError for bad options or a bad replay.
int run_replay(const ReplayArgs& a, std::optional<render::SceneDesc> world = std::nullopt);

}  // namespace groundstar::cli
