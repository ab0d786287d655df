#pragma once
// Triangle meshes in world coordinates: metres, z up.

#include <array>
#include <cstdint>
#include <vector>

#include "groundstar/common/geometry.hpp"

namespace groundstar::worlds {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // indices into `vertices`

  bool empty() const { return triangles.empty(); }
  Aabb bounds() const;
  /// Appends `other`, re-basing its indices.
  void append(const TriangleMesh& other);
  /// Applies p -> R p + t to every vertex.
  void transform(const Eigen::Matrix3d& rotation, const Vec3& translation);
};

}  // namespace groundstar::worlds
