#pragma once
// A World is built once and never changes: geometry, the planning grid, and the mission.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "groundstar/worlds/grid_spec.hpp"
#include "groundstar/worlds/mesh.hpp"

namespace groundstar::worlds {

/// A contiguous range of `World::mesh` triangles that came from one source.
struct MeshPart {
  std::string source;  // file name or primitive description, for messages
  std::uint32_t first_triangle = 0;
  std::uint32_t triangle_count = 0;
  /// Fill the inside of this part when voxelising (closed solids, or a height surface
  /// whose underside is solid). False: only the cells its triangles touch.
  bool solid = true;
};

/// An exact box obstacle (also present in `mesh`), for physics that prefers primitives.
struct BoxObstacle {
  Vec3 center_m = Vec3::Zero();
  Vec3 half_extents_m = Vec3::Constant(0.5);
  double yaw_rad = 0.0;
  /// Index into World::parts of the same box as triangles; -1 when it has none.
  std::int32_t part = -1;
};

struct World {
  std::string name;
  std::string source;  // scene file, mesh file, or "builtin:<name>"
  TriangleMesh mesh;   // every solid surface except the floor
  std::vector<MeshPart> parts;
  std::vector<BoxObstacle> boxes;
  GridSpec grid;
  /// An infinite plane at z = grid.origin_m.z() under the whole map.
  bool floor = false;
  std::optional<Vec3> start_m;
  std::optional<Vec3> goal_m;
  std::string vehicle;       // built-in vehicle name or a vehicle file path; empty: default
  std::string planner_yaml;  // the scene's `planner:` section as YAML text; empty: defaults
  std::string sim_yaml;      // the scene's `sim:` section (simulation settings); empty: defaults
  /// Every file the world was read from (the scene, its meshes, its vehicle file), as
  /// opened, so a command can refuse to write over one of them.
  std::vector<std::filesystem::path> input_files;

  /// Appends a part to `mesh` and `parts`.
  void add_part(const TriangleMesh& part, std::string part_source, bool solid = true);
  /// Adds an exact box: its closed mesh as a solid part and its record in `boxes`.
  /// Preconditions: sizes > 0.
  void add_box(const Vec3& center_m, const Vec3& size_m, double yaw_rad, std::string part_source);
};

}  // namespace groundstar::worlds
