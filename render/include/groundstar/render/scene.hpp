#pragma once
// What the renderer draws, as plain data: triangles, an optional floor, octree leaves, a
// path coloured by segment kind, start and goal markers and the vehicle's bodies. Built
// from a World, an Octree and a plan (the CLI converts plan files to planner::PathSegment
// lists: the planner's own segments, one type for the concept).

#include <optional>
#include <vector>

#include "groundstar/common/geometry.hpp"
#include "groundstar/planner/drape.hpp"
#include "groundstar/sim/replay.hpp"
#include "groundstar/worlds/mesh.hpp"

namespace groundstar::planner {
class Octree;
}
namespace groundstar::worlds {
struct World;
struct GridSpec;
}  // namespace groundstar::worlds

namespace groundstar::render {

/// A free octree leaf's box, with its level (size 2^level cells) for colouring.
struct LeafBox {
  Aabb box;
  int level = 0;
};

struct SceneDesc {
  worlds::TriangleMesh mesh;      // obstacles and terrain, drawn grey
  std::optional<double> floor_z;  // an infinite floor, drawn over floor_area
  Aabb floor_area;                // x-y extent of the floor (z ignored)
  double grid_step_m = 0.0;       // floor grid spacing; 0: chosen from the floor's size
  std::vector<LeafBox> leaves;
  int max_leaf_level = 0;  // for the colour scale
  /// Drawn in the paper's colours by kind: red on the ground, black on obstacles; climbs and
  /// descents stand out, and drops (falls taller than the step limit) stand out from them.
  std::vector<planner::PathSegment> path;
  std::optional<Vec3> start, goal;
  std::vector<sim::ReplayBody> bodies;  // posed per frame

  /// Everything static that is drawn (mesh, floor area, path, markers, leaves).
  Aabb bounds() const;
};

/// What a figure shows (`--show mesh,octree,path,grid`).
struct Layers {
  bool mesh = true;
  bool floor = true;  // the floor plane itself, whenever the scene has one
  bool grid = true;   // grid lines on the floor
  bool octree = false;
  bool path = true;  // path and start/goal markers
};

/// Maps with more columns than this draw their cloud points as nothing: the surface of a whole
/// kilometre map would not fit a figure's memory (16 M columns: 4 km at 1 m, 200 m at 5 cm).
inline constexpr double kMaxCloudSurfaceColumns = 16.0 * 1024 * 1024;

/// The world's mesh, floor and start/goal. The floor area is the grid's x-y extent. A cloud's
/// points are drawn as the surface of the cells they mark (worlds::surface_mesh) on maps of at
/// most kMaxCloudSurfaceColumns columns.
[[nodiscard]] SceneDesc scene_from_world(const worlds::World& world);

/// Every free leaf of `octree` inside `grid` (leaves in the padding are occupied).
[[nodiscard]] std::vector<LeafBox> free_leaf_boxes(const planner::Octree& octree,
                                                   const worlds::GridSpec& grid);

/// Segments for a path without kinds (a replay's): vertical changes of more than
/// `step_m` become climbs or descents; flat parts are ground within `step_m` of `floor_z`
/// (or everywhere without a floor), else obstacle.
[[nodiscard]] std::vector<planner::PathSegment> classify_path(const std::vector<Vec3>& points,
                                                              std::optional<double> floor_z,
                                                              double step_m = 0.01);

}  // namespace groundstar::render
