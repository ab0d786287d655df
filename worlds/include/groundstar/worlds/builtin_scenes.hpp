#pragma once
// Seeded, file-free scenes: the paper's two scenarios and small test worlds.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "groundstar/worlds/world.hpp"

namespace groundstar::worlds {

struct BuiltinOptions {
  std::uint64_t seed = 1;
};

/// Names accepted by builtin_scene().
std::vector<std::string> builtin_scene_names();
bool is_builtin_scene(std::string_view name);

/// Builds a built-in scene; throws InputError for an unknown name.
World builtin_scene(std::string_view name, const BuiltinOptions& options = {});

}  // namespace groundstar::worlds
