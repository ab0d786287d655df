#pragma once
// Shared by `groundstar render` and `groundstar bench render`.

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

}  // namespace groundstar::cli
