#pragma once
// Seeded, file-free scenes: the paper's two scenarios, the calibration scenes (step, ramp,
// stairs) and the default mission (yard).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "groundstar/worlds/world.hpp"

namespace groundstar::worlds {

struct BuiltinOptions {
  std::uint64_t seed = 1;
};

/// Base names accepted by builtin_scene(): paper-s1, paper-s2, step, ramp, stairs, yard.
std::vector<std::string> builtin_scene_names();

/// Whether `name` names a built-in scene: a base name, optionally followed by ':' and a
/// parameter (`step:0.15`). The parameter is checked by builtin_scene(), so `step:abc` is a
/// built-in name whose parameter is wrong.
bool is_builtin_scene(std::string_view name);

/// Builds a built-in scene. `step:H` (height, m), `ramp:DEG` (angle) and `stairs:R` (rise per
/// step, m) take a parameter after a colon; the others take none. Throws InputError for an
/// unknown name, or a parameter that is not a number or out of range (naming scene and value).
World builtin_scene(std::string_view name, const BuiltinOptions& options = {});

// --- Calibration scenes -----------------------------------------------------------------
// A floor and one obstacle spanning the map's whole width (y), so there is no way around it;
// x is the driving direction. Start on the floor before the obstacle, goal on the platform
// behind it, both at the y centre. The grid is `top + 1 m` high (top: the platform's height).
// Every box (the platforms) is also in World::boxes; ramps and stairs are mesh parts only.
// Vehicle: ugv-small. Each generator throws InputError for a bad spec (naming the field).

/// A raised platform of `height_m` from x = step_x_m to the map's far end.
struct StepSceneSpec {
  double height_m = 0.1;  // > 0, <= 2
  double resolution_m = 0.01;
  double length_m = 6.0;  // map size along x
  double width_m = 2.0;   // map size along y
  double step_x_m = 2.0;  // where the platform starts
  double start_x_m = 0.75;
  double goal_x_m = 4.5;
};
World make_step_scene(const StepSceneSpec& spec = {});

/// A ramp of `angle_deg` rising along +x from ramp_x_m up to a platform of `height_m`
/// (length height / tan(angle)), then the platform for `platform_length_m` to the map end.
/// Goal in the middle of the platform.
struct RampSceneSpec {
  double angle_deg = 15.0;  // > 0, < 60
  double height_m = 0.4;
  double resolution_m = 0.01;
  double width_m = 2.0;
  double ramp_x_m = 1.5;
  double platform_length_m = 3.0;
  double start_x_m = 0.75;
};
World make_ramp_scene(const RampSceneSpec& spec = {});

/// `steps` steps of `rise_m` and `depth_m` from stairs_x_m, then a platform at the top
/// (steps * rise_m high) for `platform_length_m` to the map end. Goal in its middle.
struct StairsSceneSpec {
  int steps = 3;         // 1..100
  double rise_m = 0.08;  // > 0, <= 1
  double depth_m = 0.5;
  double resolution_m = 0.01;
  double width_m = 2.0;
  double stairs_x_m = 1.5;
  double platform_length_m = 3.0;
  double start_x_m = 0.75;
};
World make_stairs_scene(const StairsSceneSpec& spec = {});

/// The default mission: a fixed 20 m x 20 m yard at 0.05 m cells for ugv-small, laid out in
/// builtin_scenes.cpp. Its route climbs a curb and a low step, drives a ramp up to a deck
/// and weaves around crates, walls and pallets (pallets are too tall for ugv-small).
World make_yard_scene();

}  // namespace groundstar::worlds
