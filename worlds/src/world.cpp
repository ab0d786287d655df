#include "groundstar/worlds/world.hpp"

#include <utility>

#include "groundstar/worlds/mesh_io.hpp"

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

}  // namespace groundstar::worlds
