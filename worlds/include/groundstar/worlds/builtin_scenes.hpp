#pragma once
// Seeded, file-free scenes: the paper's two scenarios, the calibration scenes (step, ramp,
// stairs), the default mission (yard), a generated 1 km terrain (terrain-1km) and a 1 km
// town (town-1km).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "groundstar/worlds/world.hpp"

namespace groundstar::worlds {

struct BuiltinOptions {
  std::uint64_t seed = 1;
};

/// Base names accepted by builtin_scene(): paper-s1, paper-s2, step, ramp, stairs, yard,
/// terrain-1km, town-1km.
[[nodiscard]] std::vector<std::string> builtin_scene_names();

/// Whether `name` names a built-in scene: a base name, optionally followed by ':' and a
/// parameter (`step:0.15`). The parameter is checked by builtin_scene(), so `step:abc` is a
/// built-in name whose parameter is wrong.
[[nodiscard]] bool is_builtin_scene(std::string_view name);

/// Whether builtin_scene(name) uses `options.seed` (paper-s1, paper-s2 at either scale,
/// terrain-1km, town-1km); the others are fixed. False for a name that is not a built-in.
[[nodiscard]] bool builtin_scene_uses_seed(std::string_view name);

/// Builds a built-in scene. `step:H` (height, m), `ramp:DEG` (angle) and `stairs:R` (rise per
/// step, m) take a parameter after a colon; `paper-s1:small` and `paper-s2:small` are the
/// paper's layouts scaled for ugv-small (a layout cell 0.156 m across and 0.031 m of box
/// height, so the low boxes are 0.031, 0.0625 and 0.094 m: under, at and over ugv-small's
/// step limit; 20 m x 20 m x 2.5 m at 1/64 m cells; vehicle ugv-small), and `:large` the
/// same layouts for ugv-large (twice the size: a layout cell 0.3125 m across and 0.0625 m of
/// height, low boxes 0.0625, 0.125 and 0.1875 m; 40 m x 40 m x 5 m at 1/32 m cells); the
/// others take none. `paper-s1`, `paper-s2` (either scale) and `terrain-1km` use `options.seed`;
/// the others are fixed. Throws InputError for an unknown name, or a parameter that is not a number
/// or out of range (naming scene and value).
[[nodiscard]] World builtin_scene(std::string_view name, const BuiltinOptions& options = {});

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
[[nodiscard]] World make_step_scene(const StepSceneSpec& spec = {});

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
[[nodiscard]] World make_ramp_scene(const RampSceneSpec& spec = {});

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
[[nodiscard]] World make_stairs_scene(const StairsSceneSpec& spec = {});

/// The default mission: a fixed 20 m x 20 m yard at 0.05 m cells for ugv-small, laid out in
/// builtin_scenes.cpp. Its route climbs a curb and a low step, drives a ramp up to a deck
/// and weaves around crates, walls and pallets (pallets are too tall for ugv-small).
[[nodiscard]] World make_yard_scene();

// --- Terrain ------------------------------------------------------------------------------

/// A 1 km x 1 km hilly terrain for planning at scale (issue "Scale"): a seeded height field
/// (one open, single-sided surface whose underside is solid), a road in a valley crossing the
/// map, a bridge deck over the road (two surfaces in one column: road under, deck over) and a
/// tunnel (a ridge of boxes the road passes through). Start and goal near opposite corners.
/// Vehicle ugv-large; planner setting heuristic_weight 1.1 (weighted A*).
struct TerrainSceneSpec {
  double size_m = 1000.0;       // map side in x and y
  double resolution_m = 0.25;   // cell size; the grid is size_m / resolution_m cells across
  double height_m = 200.0;      // map height (z from 0)
  int vertices_per_side = 224;  // height-field vertices per side: 2 (n-1)^2 ~ 99.5k triangles
  std::uint64_t seed = 1;
};

/// Builds the terrain (layout in builtin_scenes.cpp). Grid origin (0, 0, 0), `floor = false`
/// (the terrain is the ground), vehicle ugv-large. Parts: the height field first (one solid
/// part of 2 (n-1)^2 triangles, counter-clockwise seen from above), then the bridge deck and
/// the tunnel's three blocks, each also in World::boxes. Every triangle of the height field
/// is at most 20 degrees steep. Start about (20, 20) and goal about (size - 20, size - 20)
/// (2% of the size in from the corners on maps under 1 km), their z on the height field.
/// Named `terrain-1km` for a 1000 m map, `terrain-<size>m` otherwise; source "builtin:"
/// + name. The same spec gives the same mesh, bit for bit. Throws InputError naming the
/// field and value for a bad spec, or a height_m too low for the hills.
[[nodiscard]] World make_terrain_scene(const TerrainSceneSpec& spec = {});

/// Where the road, bridge and tunnel are. They depend on size_m and resolution_m (on fine
/// grids the road and the rim lie on cell planes), not on the seed or the vertex count. The road
/// runs along y over the whole map; its flat bottom (road_z_m) is road_width_m wide, centred on
/// road_center_x_m, with banks up to a flat rim at bank_top_z_m, valley_width_m apart. Boxes are
/// axis-aligned, given by centre and size.
struct TerrainLandmarks {
  double road_center_x_m = 0.0;
  double road_width_m = 0.0;
  double road_z_m = 0.0;
  double bank_top_z_m = 0.0;
  double valley_width_m = 0.0;  // between the bank tops
  /// Spans the valley along x at bridge_deck_center_m.y(); its top is bank_top_z_m and its
  /// ends are buried in the rim, so it is driven onto from the terrain without a step.
  Vec3 bridge_deck_center_m = Vec3::Zero();
  Vec3 bridge_deck_size_m = Vec3::Zero();
  /// Over the road at tunnel_roof_center_m.y(), spanning the road's width between the two
  /// side blocks; its underside is the tunnel's ceiling.
  Vec3 tunnel_roof_center_m = Vec3::Zero();
  Vec3 tunnel_roof_size_m = Vec3::Zero();
  double tunnel_ridge_top_z_m = 0.0;  // top of the roof and both side blocks, above the rim
};
/// Throws InputError for a bad spec, like make_terrain_scene().
[[nodiscard]] TerrainLandmarks terrain_landmarks(const TerrainSceneSpec& spec = {});

/// The terrain's height field as make_terrain_scene() triangulates it (no bridge, no tunnel).
/// Vertex (i, j) is (xs_m[i], ys_m[j], z_m[j * xs_m.size() + i]). Rows are evenly spaced;
/// columns are too except that the valley's edges (road edges, bank tops) fall on columns,
/// so the road's bottom and the rim are flat in the triangles. Each grid square is split
/// along its diagonal from (i, j) to (i + 1, j + 1).
struct TerrainHeightField {
  std::vector<double> xs_m;
  std::vector<double> ys_m;
  std::vector<double> z_m;

  /// Height of the triangulated surface at (x, y), clamped to the map: the triangle's plane,
  /// so it matches the mesh to rounding.
  double height_at(double x_m, double y_m) const;
};
/// Builds the height field alone (about as costly as the scene). Throws like
/// make_terrain_scene().
[[nodiscard]] TerrainHeightField make_terrain_height_field(const TerrainSceneSpec& spec = {});

/// make_terrain_height_field(spec).height_at(x_m, y_m): builds the field on every call, so
/// for many points build it once.
[[nodiscard]] double terrain_height(const TerrainSceneSpec& spec, double x_m, double y_m);

// --- Town ---------------------------------------------------------------------------------

/// Blocks of town-1km are this far apart (centre to centre), streets between them this wide.
inline constexpr double kTownBlockPitchM = 100.0;
inline constexpr double kTownStreetM = 16.0;

/// A kilometre of town where the planning resolution matters (issue "Kilometre worlds"):
/// streets on the floor between square blocks, each a building (a tall box), a square or a
/// terrace. Squares and terraces stand on a kerbed slab 0.04-0.15 m high with a dropped kerb
/// (a 6 degree ramp) in the middle of each side; a 0.5 m wall crosses each square's middle,
/// open in the middle where bollards stand 0.6 or 1.2 m apart (ugv-small fits through both,
/// ugv-large through the wider only), and 1-4 planters (0.4 m low walls) lie about it. A
/// terrace is a 1.5 m platform on its slab with stairs of 0.15 m steps up its west side and a
/// ramp of 10-25 degrees up its south side. A bridge deck 4 m over one street joins the two
/// squares beside it (a 12 degree ramp up in each): the street is an underpass. Kerbs under a
/// 0.2 m cell are one cell there, a step neither UGV may climb, so at 0.2 m both use the
/// dropped kerbs; at 0.05 m ugv-large (0.16 m step) climbs every kerb and the stairs,
/// ugv-small (0.084 m) only the 0.04 m kerbs. Start and goal in opposite corner streets.
struct TownSceneSpec {
  double size_m = 1000.0;      // map side in x and y, [200, 4000]; blocks: size / 100
  double resolution_m = 0.05;  // (0.01 .. 2]
  double height_m = 32.0;      // map height; buildings are 8 to 30 m (at most height - 2)
  std::uint64_t seed = 1;
};

struct TownBlock {
  enum Kind { kBuilding, kSquare, kTerrace };
  Kind kind = kBuilding;
  Eigen::Vector2d min_m = Eigen::Vector2d::Zero(), max_m = Eigen::Vector2d::Zero();
  double kerb_m = 0.0;         // squares and terraces: the slab's height
  double height_m = 0.0;       // buildings
  double bollard_gap_m = 0.0;  // squares
  double ramp_deg = 0.0;       // terraces
  int planters = 0;            // squares
};

/// The town's layout, from its seed: blocks row by row (x fastest), the bridge.
struct TownLandmarks {
  double block_pitch_m = kTownBlockPitchM;
  double street_width_m = kTownStreetM;
  int blocks_per_side = 0;
  std::vector<TownBlock> blocks;
  Vec3 bridge_deck_center_m = Vec3::Zero();
  Vec3 bridge_deck_size_m = Vec3::Zero();
  std::array<int, 2> bridge_blocks{0, 0};  // the two squares it joins (west, east)
};

/// Builds the town: grid origin (0, 0, 0), a floor (the streets), vehicle ugv-small,
/// planner setting heuristic_weight 1.1. Named `town-1km` for a 1000 m map, `town-<size>m`
/// otherwise. The same spec gives the same mesh. Throws InputError naming a bad field.
[[nodiscard]] World make_town_scene(const TownSceneSpec& spec = {});
/// Throws like make_town_scene().
[[nodiscard]] TownLandmarks town_landmarks(const TownSceneSpec& spec = {});

}  // namespace groundstar::worlds
