#pragma once
// A World is built once and never changes: geometry, the planning grid, and the mission.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "groundstar/worlds/grid_spec.hpp"
#include "groundstar/worlds/height_field.hpp"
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

/// A range of `World::points` that came from one cloud file, and how its points become cells.
struct PointPart {
  std::string source;  // file name, for messages
  std::size_t first_point = 0;
  std::size_t point_count = 0;
  /// A cell is occupied when at least this many of the part's points fall in it (an outlier
  /// filter: single stray returns do not become obstacles). >= 1.
  std::uint32_t min_points = 1;
  /// A cloud is a shell: each occupied cell also fills the cells below it down to this depth
  /// (metres; infinity: to the map's bottom), so the ground is solid. 0: only the cells
  /// the points fall in.
  double fill_depth_m = std::numeric_limits<double>::infinity();
  /// A point marks the cell its surface lies on: the cell under it, and, within this many
  /// metres above a cell's top face, that cell (so a surface on a cell boundary with this
  /// much noise stays one level). Heights err low by at most this. >= 0.
  double height_tolerance_m = 0.0;
};

/// An axis-aligned block of occupied space (metres): a leaf of a voxel map such as an
/// OctoMap (or a block of its unknown space, where that counts as occupied). A cell is
/// occupied when a block covers part of it, not only a face or an edge of it.
struct VoxelBlock {
  Eigen::Vector3f min_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f max_m = Eigen::Vector3f::Zero();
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
  /// Every cloud point (metres, placed in the world), and the parts they came from.
  std::vector<Eigen::Vector3f> points;
  std::vector<PointPart> point_parts;
  /// Occupied blocks of voxel maps (OctoMap files), placed in the world.
  std::vector<VoxelBlock> blocks;
  /// Elevation rasters, placed in the world: ground surfaces, solid below.
  std::vector<HeightField> fields;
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

  /// Appends a cloud's points and their part. Preconditions: min_points >= 1, depth >= 0.
  void add_points(const std::vector<Eigen::Vector3f>& cloud, std::string part_source,
                  std::uint32_t min_points = 1,
                  double fill_depth_m = std::numeric_limits<double>::infinity(),
                  double height_tolerance_m = 0.0);
  /// The box around the triangles, the points, the blocks and the height fields; empty when
  /// there are none.
  [[nodiscard]] Aabb geometry_bounds() const;
  /// Whether there is any geometry to voxelise: triangles, points, blocks or height fields.
  [[nodiscard]] bool has_geometry() const {
    return !mesh.empty() || has_cell_geometry() || !fields.empty();
  }
  /// Whether some geometry is given as cells rather than surfaces (cloud points, voxel-map
  /// blocks): physics and figures use the surface of the cells it marks.
  [[nodiscard]] bool has_cell_geometry() const { return !points.empty() || !blocks.empty(); }
  /// Appends a part to `mesh` and `parts`.
  void add_part(const TriangleMesh& part, std::string part_source, bool solid = true);
  /// Adds an exact box: its closed mesh as a solid part and its record in `boxes`.
  /// Preconditions: sizes > 0.
  void add_box(const Vec3& center_m, const Vec3& size_m, double yaw_rad, std::string part_source);
};

}  // namespace groundstar::worlds
