#include "groundstar/worlds/mesh.hpp"

namespace groundstar::worlds {

Aabb TriangleMesh::bounds() const {
  Aabb b;
  // Only referenced vertices count: an unused stray vertex must not inflate the grid.
  for (const auto& t : triangles) {
    for (std::uint32_t i : t) b.extend(vertices[i]);
  }
  return b;
}

void TriangleMesh::append(const TriangleMesh& other) {
  if (&other == this) {  // inserting a vector's own range into it is undefined
    const TriangleMesh copy = other;
    append(copy);
    return;
  }
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles)
    triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void TriangleMesh::transform(const Eigen::Matrix3d& rotation, const Vec3& translation) {
  for (Vec3& v : vertices) v = rotation * v + translation;
}

}  // namespace groundstar::worlds
