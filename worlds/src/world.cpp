#include "groundstar/worlds/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "groundstar/common/contracts.hpp"
#include "groundstar/worlds/mesh_io.hpp"
#include "groundstar/worlds/primitives.hpp"

namespace groundstar::worlds {

void World::add_part(const TriangleMesh& part, std::string part_source, bool solid) {
  validate_mesh(part, part_source);  // primitives too: no NaN, nothing beyond 1e7 m
  MeshPart p;
  p.source = std::move(part_source);
  p.first_triangle = static_cast<std::uint32_t>(mesh.triangles.size());
  p.triangle_count = static_cast<std::uint32_t>(part.triangles.size());
  p.solid = solid;
  mesh.append(part);
  parts.push_back(std::move(p));
}

void World::add_points(const std::vector<Eigen::Vector3f>& cloud, std::string part_source,
                       std::uint32_t min_points, double fill_depth_m, double height_tolerance_m) {
  GS_CHECK(min_points >= 1 && fill_depth_m >= 0.0 && height_tolerance_m >= 0.0, part_source);
  PointPart p;
  p.source = std::move(part_source);
  p.first_point = points.size();
  p.point_count = cloud.size();
  p.min_points = min_points;
  p.fill_depth_m = fill_depth_m;
  p.height_tolerance_m = height_tolerance_m;
  points.insert(points.end(), cloud.begin(), cloud.end());
  point_parts.push_back(std::move(p));
}

Aabb World::geometry_bounds() const {
  Aabb b = mesh.bounds();
  for (const Eigen::Vector3f& p : points) b.extend(p.cast<double>());
  for (const VoxelBlock& k : blocks) {
    b.extend(k.min_m.cast<double>());
    b.extend(k.max_m.cast<double>());
  }
  for (const HeightField& f : fields) {
    const Aabb fb = f.bounds();
    if (!fb.empty()) {
      b.extend(fb.min);
      b.extend(fb.max);
    }
  }
  return b;
}

Aabb HeightField::bounds() const {
  Aabb b;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (const float z : z_m) {
    if (std::isfinite(z)) {
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  }
  if (!(lo <= hi)) return b;
  b.extend(Vec3(x0_m, y0_m, double(lo)));
  b.extend(Vec3(x0_m + dx_m * (nx - 1), y0_m + dy_m * (ny - 1), double(hi)));
  return b;
}

void World::add_box(const Vec3& center_m, const Vec3& size_m, double yaw_rad,
                    std::string part_source) {
  BoxSpec spec;
  spec.center_m = center_m;
  spec.size_m = size_m;
  spec.yaw_deg = yaw_rad * 180.0 / std::numbers::pi;
  add_part(make_box(spec), std::move(part_source));
  boxes.push_back({center_m, size_m / 2, yaw_rad, static_cast<std::int32_t>(parts.size() - 1)});
}

}  // namespace groundstar::worlds
