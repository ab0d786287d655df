#include "groundstar/worlds/world.hpp"

#include <numbers>
#include <utility>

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
