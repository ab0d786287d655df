#include "groundstar/render/scene.hpp"

#include <cmath>

#include "groundstar/planner/octree.hpp"
#include "groundstar/worlds/columns.hpp"
#include "groundstar/worlds/voxelizer.hpp"
#include "groundstar/worlds/world.hpp"

namespace groundstar::render {

Aabb SceneDesc::bounds() const {
  Aabb b = mesh.bounds();
  if (floor_z && !floor_area.empty()) {
    b.extend(Vec3(floor_area.min.x(), floor_area.min.y(), *floor_z));
    b.extend(Vec3(floor_area.max.x(), floor_area.max.y(), *floor_z));
  }
  for (const planner::PathSegment& s : path) {
    b.extend(s.from);
    b.extend(s.to);
  }
  if (start) b.extend(*start);
  if (goal) b.extend(*goal);
  for (const LeafBox& l : leaves) b.extend(l.box);
  return b;
}

SceneDesc scene_from_world(const worlds::World& world) {
  SceneDesc s;
  s.mesh = world.mesh;
  const auto& n = world.grid.size_cells;
  if (world.has_cell_geometry() && double(n[0]) * double(n[1]) <= kMaxCloudSurfaceColumns) {
    // Clouds and voxel maps are drawn as the surface of the cells they mark, as the planner
    // and physics see them.
    worlds::VoxelizeOptions vo;
    vo.meshes = false;
    s.mesh.append(worlds::surface_mesh(worlds::voxelize_columns(world, vo)));
  }
  for (const worlds::HeightField& f : world.fields) {
    // A raster is drawn as its triangles (those the planner and physics use), up to a
    // million samples (larger ones are left out of figures: 144 MB of triangles).
    if (double(f.nx) * double(f.ny) > 1024.0 * 1024.0) continue;
    worlds::TriangleMesh m;
    f.for_each_triangle(0, f.nx, 0, f.ny, [&](const Vec3& a, const Vec3& b, const Vec3& c, float) {
      const auto v = std::uint32_t(m.vertices.size());
      m.vertices.insert(m.vertices.end(), {a, b, c});
      m.triangles.push_back({v, v + 1, v + 2});
    });
    s.mesh.append(m);
  }
  const Aabb grid = world.grid.bounds();
  if (world.floor) {
    s.floor_z = grid.min.z();
    s.floor_area = grid;
  }
  s.start = world.start_m;
  s.goal = world.goal_m;
  return s;
}

std::vector<LeafBox> free_leaf_boxes(const planner::Octree& octree, const worlds::GridSpec& grid) {
  std::vector<LeafBox> out;
  const CellIndex hi{grid.size_cells[0], grid.size_cells[1], grid.size_cells[2]};
  const double res = grid.resolution_m;
  octree.for_each_leaf_in_box({0, 0, 0}, hi, [&](const planner::OctreeLeaf& leaf) {
    if (leaf.occupied) return;
    const planner::OctreeKey& k = leaf.key;
    const std::int32_t n = k.size();
    LeafBox box;
    box.level = k.level;
    // Clip to the grid: a free leaf lies inside it, but be safe with odd sizes.
    box.box.min = grid.origin_m + res * Vec3(k.x, k.y, k.z);
    box.box.max = grid.origin_m + res * Vec3(std::min(k.x + n, hi.x), std::min(k.y + n, hi.y),
                                             std::min(k.z + n, hi.z));
    out.push_back(box);
  });
  return out;
}

std::vector<planner::PathSegment> classify_path(const std::vector<Vec3>& points,
                                                std::optional<double> floor_z, double step_m) {
  using planner::SegmentKind;
  std::vector<planner::PathSegment> out;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec3 &a = points[i - 1], &b = points[i];
    const double dz = b.z() - a.z();
    const double dxy = std::hypot(b.x() - a.x(), b.y() - a.y());
    SegmentKind kind = SegmentKind::kGround;
    if (std::abs(dz) > step_m && std::abs(dz) > dxy) {
      kind = dz > 0 ? SegmentKind::kClimb : SegmentKind::kDescent;
    } else if (floor_z && std::max(a.z(), b.z()) > *floor_z + step_m) {
      kind = SegmentKind::kObstacle;
    }
    out.push_back({kind, a, b, dz});
  }
  return out;
}

}  // namespace groundstar::render
